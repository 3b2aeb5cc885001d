// btit's check of a planner parameter's value against what the parameter declares, made before
// OMPL sees the value. OMPL 1.5.2 parses parameter text with stoul/stoi/stod and keeps whatever
// prefix parses: "-1" becomes 4294967295, "5abc" 5, "1e3" 1, "2.5" 2, "yes" true, and a value
// outside the range suggestion reaches the planner (AIT* aborts on samples_per_batch=0).
#pragma once

#include <ompl/base/GenericParam.h>

#include <string>
#include <vector>

namespace btit::algorithms {

/// What a declared OMPL parameter admits: the C++ type of its SpecificParam, and its range
/// suggestion read as a closed interval ("lo:step:hi" or "lo:hi") or a list of choices ("a,b").
struct ParameterDeclaration {
  enum class Type { Boolean, Integer, Unsigned, Real, Text, Other };
  Type type = Type::Other;
  /// Whether the range suggestion gave an interval; lower/upper are then its ends.
  bool bounded = false;
  double lower = 0.0;
  double upper = 0.0;
  /// The allowed values when the suggestion is a list (empty: no list).
  std::vector<std::string> choices;
};

/// The declaration of param, from its dynamic type and its range suggestion; an integer's
/// interval is also clipped to what its type holds.
ParameterDeclaration declarationOf(const ompl::base::GenericParam& param);

/// A range suggestion read on its own (type Other): "1:1:1000" and "1.0:3.0" are intervals,
/// "0,1" and "r-disc,k-nearest" lists; anything else admits every value.
ParameterDeclaration suggestedRange(const std::string& suggestion);

/// "an integer in [1, 1000]", "one of r-disc, k-nearest", "0 or 1": what declaration admits.
std::string describeAllowed(const ParameterDeclaration& declaration);

/// The result of checking one value: the text to hand to OMPL (its canonical spelling), or a
/// problem saying what is wrong.
struct CheckedValue {
  std::string canonical;
  /// Empty when the value is admitted.
  std::string problem;
};

/// Checks text against declaration. Integers must be whole numbers written in decimal (1e3 is
/// 1000, 2.5 is refused) and fit the type; reals must be finite decimal numbers; booleans are
/// 0, 1, true or false; every value must lie in the declared interval or list.
CheckedValue checkParameterValue(const ParameterDeclaration& declaration, const std::string& text);

}  // namespace btit::algorithms
