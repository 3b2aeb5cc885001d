#include "algorithms/ParameterCheck.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "common/Text.h"

namespace btit::algorithms {

namespace {

using ompl::base::GenericParam;
using ompl::base::SpecificParam;
using Type = ParameterDeclaration::Type;

template <typename T>
bool declaredAs(const GenericParam& param) {
  return dynamic_cast<const SpecificParam<T>*>(&param) != nullptr;
}

Type typeOf(const GenericParam& param) {
  if (declaredAs<bool>(param)) {
    return Type::Boolean;
  }
  if (declaredAs<int>(param) || declaredAs<long>(param) || declaredAs<long long>(param)) {
    return Type::Integer;
  }
  if (declaredAs<unsigned int>(param) || declaredAs<unsigned long>(param) ||
      declaredAs<unsigned long long>(param)) {
    return Type::Unsigned;
  }
  if (declaredAs<double>(param) || declaredAs<float>(param) || declaredAs<long double>(param)) {
    return Type::Real;
  }
  if (declaredAs<std::string>(param)) {
    return Type::Text;
  }
  return Type::Other;
}

// Limits of the declared type, so that an admitted integer never wraps in OMPL's conversion.
void typeLimits(const GenericParam& param, double& lower, double& upper) {
  lower = -std::numeric_limits<double>::max();
  upper = std::numeric_limits<double>::max();
  if (declaredAs<int>(param)) {
    lower = std::numeric_limits<int>::min();
    upper = std::numeric_limits<int>::max();
  } else if (declaredAs<unsigned int>(param)) {
    lower = 0.0;
    upper = std::numeric_limits<unsigned int>::max();
  } else if (declaredAs<long>(param) || declaredAs<long long>(param)) {
    lower = -9.0e18;
    upper = 9.0e18;
  } else if (declaredAs<unsigned long>(param) || declaredAs<unsigned long long>(param)) {
    lower = 0.0;
    upper = 1.8e19;
  }
}

// A decimal number and nothing else: strtod alone would also take "nan", "inf", hexadecimal
// and leading blanks.
bool parseDecimal(const std::string& text, double& value) {
  if (text.empty() || text.find_first_not_of("0123456789+-.eE") != std::string::npos ||
      text.find_first_of("0123456789") == std::string::npos) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  // ERANGE: the text overflows a double or underflows it to zero or a subnormal number.
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  while (true) {
    const auto at = text.find(separator, begin);
    parts.push_back(text.substr(begin, at - begin));
    if (at == std::string::npos) {
      return parts;
    }
    begin = at + 1;
  }
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", value);
  return text;
}

}  // namespace

ParameterDeclaration declarationOf(const GenericParam& param) {
  ParameterDeclaration declaration = suggestedRange(param.getRangeSuggestion());
  declaration.type = typeOf(param);
  if (declaration.type == Type::Integer || declaration.type == Type::Unsigned) {
    double lower = 0.0;
    double upper = 0.0;
    typeLimits(param, lower, upper);
    declaration.lower = declaration.bounded ? std::max(declaration.lower, lower) : lower;
    declaration.upper = declaration.bounded ? std::min(declaration.upper, upper) : upper;
    declaration.bounded = true;
  }
  return declaration;
}

ParameterDeclaration suggestedRange(const std::string& suggestion) {
  ParameterDeclaration declaration;
  if (suggestion.empty()) {
    return declaration;
  }
  if (suggestion.find(':') != std::string::npos) {
    const auto parts = split(suggestion, ':');
    double lower = 0.0;
    double upper = 0.0;
    if ((parts.size() == 2 || parts.size() == 3) && parseDecimal(parts.front(), lower) &&
        parseDecimal(parts.back(), upper) && lower <= upper) {
      declaration.bounded = true;
      declaration.lower = lower;
      declaration.upper = upper;
    }
    return declaration;
  }
  declaration.choices = split(suggestion, ',');
  return declaration;
}

std::string describeAllowed(const ParameterDeclaration& declaration) {
  std::string kind;
  switch (declaration.type) {
    case Type::Boolean:
      return "0 or 1 (true or false)";
    case Type::Integer:
      kind = "an integer";
      break;
    case Type::Unsigned:
      kind = "a non-negative integer";
      break;
    case Type::Real:
      kind = "a finite number";
      break;
    case Type::Text:
    case Type::Other:
      kind = "a value";
      break;
  }
  if (!declaration.choices.empty()) {
    std::string list = "one of ";
    return list.append(joined(declaration.choices));
  }
  if (declaration.bounded) {
    kind.append(" in [").append(number(declaration.lower)).append(", ");
    kind.append(number(declaration.upper)).append("]");
  }
  return kind;
}

CheckedValue checkParameterValue(const ParameterDeclaration& declaration, const std::string& text) {
  CheckedValue checked{text, ""};
  const auto refuse = [&] {
    checked.problem = "must be ";
    checked.problem.append(describeAllowed(declaration)).append(", got '").append(text).append("'");
    return checked;
  };
  switch (declaration.type) {
    case Type::Boolean:
      // assign(1, c): GCC 12 warns (a false -Wrestrict) on assigning a literal here.
      if (text == "0" || text == "false") {
        checked.canonical.assign(1, '0');
      } else if (text == "1" || text == "true") {
        checked.canonical.assign(1, '1');
      } else {
        return refuse();
      }
      return checked;
    case Type::Integer:
    case Type::Unsigned: {
      double value = 0.0;
      if (!parseDecimal(text, value) || std::floor(value) != value) {
        return refuse();
      }
      if (declaration.bounded && (value < declaration.lower || value > declaration.upper)) {
        return refuse();
      }
      checked.canonical = number(value);
      break;
    }
    case Type::Real: {
      double value = 0.0;
      if (!parseDecimal(text, value)) {
        return refuse();
      }
      if (declaration.bounded && (value < declaration.lower || value > declaration.upper)) {
        return refuse();
      }
      // Subnormal numbers are refused: OMPL's stod throws on them. The value is re-spelled so
      // that OMPL reads back exactly what was checked.
      if (value != 0.0 && std::fabs(value) < std::numeric_limits<double>::min()) {
        return refuse();
      }
      char spelled[40];
      std::snprintf(spelled, sizeof spelled, "%.17g", value);
      checked.canonical = spelled;
      break;
    }
    case Type::Text:
    case Type::Other:
      break;
  }
  if (!declaration.choices.empty()) {
    bool listed = false;
    for (const auto& choice : declaration.choices) {
      listed = listed || choice == checked.canonical;
    }
    if (!listed) {
      return refuse();
    }
  }
  return checked;
}

}  // namespace btit::algorithms
