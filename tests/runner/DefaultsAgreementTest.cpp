// One default everywhere: what experiments/defaults.json gives a planner (btit run, btit
// validate) is what the registry builds it with (btit plan, --list-params, btit::btit users).
#include <gtest/gtest.h>

#include <string>

#include "algorithms/PlannerRegistry.h"
#include "experiments/runner/Descriptor.h"

namespace btit::runner {
namespace {

// The declared value of planner's parameter as makePlanner builds it with no user parameters.
std::string builtWith(const std::string& planner, const std::string& parameter) {
  for (const auto& declared : algorithms::declaredParameters(planner)) {
    if (declared.name == parameter) return declared.value;
  }
  return "(not declared)";
}

bool sameValue(const nlohmann::json& value, const std::string& text) {
  if (value.is_boolean()) return text == (value.get<bool>() ? "1" : "0");
  if (value.is_number()) {
    try {
      return std::stod(text) == value.get<double>();
    } catch (const std::exception&) {
      return false;
    }
  }
  return value.is_string() && value.get<std::string>() == text;
}

TEST(Defaults, EveryPlannerDefaultOfTheDescriptorsIsWhatBtitPlanBuilds) {
  int compared = 0;
  for (const auto& [planner, defaults] : runner::defaults().at("planner_defaults").items()) {
    for (const auto& [parameter, value] : defaults.at("parameters").items()) {
      EXPECT_TRUE(sameValue(value, builtWith(planner, parameter)))
          << planner << "." << parameter << ": experiments/defaults.json says " << value.dump()
          << ", the registry builds it with " << builtWith(planner, parameter);
      ++compared;
    }
  }
  // BTIT*'s nine and the baselines' r-disc and batch sizes: a vacuous pass must not look green.
  EXPECT_GE(compared, 15);
  EXPECT_EQ(builtWith("btitstar", "samples_per_batch"), "200");  // the paper's, issue 28
}

}  // namespace
}  // namespace btit::runner
