// btit checks every planner parameter value against its declared type and range before OMPL
// parses it (OMPL 1.5.2 keeps whatever prefix of the text parses).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "algorithms/ParameterCheck.h"
#include "algorithms/PlannerRegistry.h"
#include "algorithms/Problem.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "common/Error.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::algorithms {
namespace {

using Type = ParameterDeclaration::Type;

ParameterDeclaration declared(Type type, const std::string& suggestion) {
  ParameterDeclaration declaration = suggestedRange(suggestion);
  declaration.type = type;
  return declaration;
}

kinodynamic::KinodynamicSetup smallSetup() {
  return kinodynamic::KinodynamicSetup(loadProblem(testing::dataPath("good.problem.json")), {});
}

TEST(ParameterCheck, ReadsIntervalsAndListsFromRangeSuggestions) {
  const auto interval = suggestedRange("1.0:0.01:3.0");
  EXPECT_TRUE(interval.bounded);
  EXPECT_EQ(interval.lower, 1.0);
  EXPECT_EQ(interval.upper, 3.0);
  EXPECT_TRUE(suggestedRange("0.:1.").bounded);
  const auto list = suggestedRange("r-disc,k-nearest");
  EXPECT_FALSE(list.bounded);
  EXPECT_EQ(list.choices, (std::vector<std::string>{"r-disc", "k-nearest"}));
  EXPECT_FALSE(suggestedRange("").bounded);
  EXPECT_FALSE(suggestedRange("a:b:c").bounded);
}

TEST(ParameterCheck, IntegersAreWholeDecimalNumbersInTheirRange) {
  const auto count = declared(Type::Unsigned, "1:1:1000");
  for (const char* bad : {"-1", "0", "5abc", "2.5", " 5", "5 ", "0x10", "nan", "inf", "", "+", "1e",
                          "1001", "1e999", "yes"}) {
    const CheckedValue checked = checkParameterValue(count, bad);
    EXPECT_NE(checked.problem, "") << "'" << bad << "' was admitted as " << checked.canonical;
    EXPECT_NE(checked.problem.find("[1, 1000]"), std::string::npos) << checked.problem;
    EXPECT_NE(checked.problem.find(std::string("'") + bad + "'"), std::string::npos)
        << checked.problem;
  }
  EXPECT_EQ(checkParameterValue(count, "1e3").canonical, "1000");
  EXPECT_EQ(checkParameterValue(count, "300.0").canonical, "300");
  EXPECT_EQ(checkParameterValue(count, "1").problem, "");
}

TEST(ParameterCheck, RealsAreFiniteDecimalNumbersInTheirRange) {
  const auto factor = declared(Type::Real, "1.0:0.01:3.0");
  for (const char* bad : {"nan", "inf", "-inf", "1.5xyz", "1e999", "0.5", "3.01", "0x1p0", ""}) {
    EXPECT_NE(checkParameterValue(factor, bad).problem, "") << bad;
  }
  const auto share = declared(Type::Real, "0.0:0.01:1.0");
  EXPECT_NE(checkParameterValue(share, "1e-400").problem, "") << "underflows to zero";
  EXPECT_NE(checkParameterValue(share, "1e-310").problem, "") << "subnormal";
  EXPECT_EQ(std::stod(checkParameterValue(factor, "1.25").canonical), 1.25);
  EXPECT_EQ(std::stod(checkParameterValue(share, "0").canonical), 0.0);
  // A real without a declared range only has to be finite.
  EXPECT_EQ(checkParameterValue(declared(Type::Real, ""), "-1e300").problem, "");
}

TEST(ParameterCheck, BooleansAndChoices) {
  const auto flag = declared(Type::Boolean, "0,1");
  EXPECT_EQ(checkParameterValue(flag, "true").canonical, "1");
  EXPECT_EQ(checkParameterValue(flag, "0").canonical, "0");
  for (const char* bad : {"yes", "2", "-1", "", "on"}) {
    EXPECT_NE(checkParameterValue(flag, bad).problem, "") << bad;
  }
  const auto mode = declared(Type::Text, "eager,lazy");
  EXPECT_EQ(checkParameterValue(mode, "lazy").problem, "");
  const CheckedValue wrong = checkParameterValue(mode, "Lazy");
  EXPECT_NE(wrong.problem.find("one of eager, lazy"), std::string::npos) << wrong.problem;
}

// Every parameter of every registered planner has a type btit checks, and its default passes
// the check (so the check refuses nothing a planner starts with).
TEST(ParameterCheck, EveryDeclaredParameterIsTypedAndItsDefaultAdmitted) {
  const auto setup = smallSetup();
  std::size_t parameters = 0;
  for (const auto& name : plannerNames()) {
    const auto planner = makePlanner(name, setup.spaceInformation(), {});
    for (const auto& [key, param] : planner->params().getParams()) {
      const ParameterDeclaration declaration = declarationOf(*param);
      EXPECT_NE(declaration.type, Type::Other) << name << "." << key;
      const std::string value = param->getValue();
      EXPECT_EQ(checkParameterValue(declaration, value).problem, "")
          << name << "." << key << " = " << value;
      ++parameters;
    }
  }
  EXPECT_GE(parameters, 60u);
}

TEST(ParameterCheck, MakePlannerRefusesBeforeOmplParses) {
  const auto setup = smallSetup();
  const std::map<std::string, std::map<std::string, std::string>> refused = {
      {"aitstar", {{"samples_per_batch", "0"}}},   // aborts on an OMPL assertion
      {"bitstar", {{"samples_per_batch", "-1"}}},  // 4294967295 after stoul
      {"abitstar", {{"use_k_nearest", "yes"}}},   {"btitstar", {{"rewire_factor", "nan"}}},
      {"eitstar", {{"batch_size", "5abc"}}},      {"rrtstar", {{"goal_bias", "1.5"}}},
  };
  for (const auto& [planner, params] : refused) {
    try {
      makePlanner(planner, setup.spaceInformation(), params);
      ADD_FAILURE() << planner << ": no error";
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(params.begin()->first), std::string::npos) << message;
      EXPECT_NE(message.find("'" + params.begin()->second + "'"), std::string::npos) << message;
      EXPECT_NE(message.find(planner), std::string::npos) << message;
    }
  }
  const auto planner = makePlanner("bitstar", setup.spaceInformation(),
                                   {{"samples_per_batch", "1e3"}, {"use_k_nearest", "false"}});
  EXPECT_EQ(plannerParameters(*planner).at("samples_per_batch"), "1000");
}

}  // namespace
}  // namespace btit::algorithms
