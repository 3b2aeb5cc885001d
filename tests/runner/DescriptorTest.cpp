// Experiment descriptors: defaults resolved as a merge patch, every mistake refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "RunnerTestSupport.h"
#include "algorithms/PlannerRegistry.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::ScratchDirectory;

const std::string kProblem =
    std::string(BTIT_SOURCE_DIR) + "/tests/algorithms/data/wall_gap_di_detour.problem.json";

json minimal() {
  return {{"problem", kProblem},
          {"planners", {{{"planner", "bitstar"}, {"label", "BIT*"}}}},
          {"trials", 2},
          {"time", 0.2}};
}

// The InputError message of resolving (and validating) descriptor, or "" when it is accepted.
std::string refusal(const json& descriptor, const std::string& text = "") {
  ScratchDirectory scratch;
  const std::string path = scratch / "descriptor.json";
  testing::writeText(path, text.empty() ? descriptor.dump() : text);
  try {
    validateExperiment(resolveDescriptor(path), path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Descriptor, DefaultsFillWhatTheDescriptorLeavesOut) {
  const Experiment experiment = resolveDescriptor(testing::dataFile("tiny.json"));
  ASSERT_EQ(experiment.configs.size(), 2u);
  EXPECT_EQ(experiment.trials, 2);
  EXPECT_DOUBLE_EQ(experiment.time, 0.2);
  EXPECT_EQ(experiment.seed, 7u);
  EXPECT_EQ(experiment.name, "tiny");
  const PlannerConfig& bit = experiment.configs[0];
  EXPECT_EQ(bit.parameters.at("use_k_nearest"), "0");
  EXPECT_EQ(bit.parameters.at("samples_per_batch"), "200");
  EXPECT_EQ(experiment.configs[1].parameters.at("samples_per_batch"), "100");
  EXPECT_EQ(bit.adapter.statesPerEdge, defaults()["adapter"]["states_per_edge"].get<int>());
  EXPECT_TRUE(experiment.problem["world"].is_object()) << "the world is inlined";
}

TEST(Descriptor, ASystemFileIsInlinedAndAResultsDirectoryCanRebuildTheExperiment) {
  json descriptor = minimal();
  descriptor["problem"] =
      std::string(BTIT_SOURCE_DIR) + "/environments/systems/triple_integrator_2d.problem.json";
  ScratchDirectory scratch;
  const std::string path = scratch / "descriptor.json";
  testing::writeText(path, descriptor.dump());
  const Experiment experiment = resolveDescriptor(path);
  const json& system = experiment.problem.at("system");
  ASSERT_TRUE(system.is_object()) << "the system file is inlined: " << system.dump();
  EXPECT_EQ(system.at("name"), "triple_integrator_2d");
  EXPECT_EQ(system.at("A").size(), 6u);
  // What a results directory keeps is self-contained: rebuilt from it alone, it is the same.
  const Experiment rebuilt = experimentFromResolved(experiment.resolved, "descriptor.json");
  EXPECT_TRUE(sameExperiment(rebuilt.resolved, experiment.resolved));
  validateExperiment(rebuilt, "descriptor.json");
}

TEST(Descriptor, InlineProblemAndAdapterPatchesApplyInOrder) {
  const Experiment experiment = resolveDescriptor(testing::dataFile("inline.json"));
  const PlannerConfig& config = experiment.configs.at(0);
  EXPECT_EQ(config.label, "BIT* 50");
  EXPECT_EQ(config.adapter.statesPerEdge, 100);
  EXPECT_FALSE(config.adapter.checkStateBounds);
  EXPECT_DOUBLE_EQ(experiment.costResolution, defaults()["cost_resolution"].get<double>());
  validateExperiment(experiment, "inline.json");
}

TEST(Descriptor, OverridesAreRecordedInTheResolvedDescriptor) {
  const Experiment experiment =
      resolveDescriptor(testing::dataFile("tiny.json"), Overrides{5, 0.5});
  EXPECT_EQ(experiment.trials, 5);
  EXPECT_EQ(experiment.resolved["trials"], 5);
  EXPECT_EQ(experiment.resolved["time"], 0.5);
}

TEST(Descriptor, ResolvingTwiceGivesTheSameExperiment) {
  const auto a = resolveDescriptor(testing::dataFile("tiny.json")).resolved;
  const auto b = resolveDescriptor(testing::dataFile("tiny.json")).resolved;
  EXPECT_TRUE(sameExperiment(a, b));
  json c = b;
  c["seed"] = 8;
  EXPECT_FALSE(sameExperiment(a, c));
  c = b;
  c["name"] = "renamed";
  EXPECT_TRUE(sameExperiment(a, c)) << "the name only labels an experiment";
  c = b;
  c["trials"] = b.at("trials").get<long>() + 10;
  EXPECT_FALSE(sameExperiment(a, c));
  EXPECT_TRUE(sameExperimentButTrials(a, c)) << "more trials of the same experiment";
  c["seed"] = 8;
  EXPECT_FALSE(sameExperimentButTrials(a, c));
}

TEST(Descriptor, MinimalDescriptorIsValid) {
  EXPECT_EQ(refusal(minimal()), "");
}

TEST(Descriptor, MalformedJsonNamesTheFile) {
  const std::string message = refusal({}, "{\"trials\": 2,");
  EXPECT_NE(message.find("descriptor.json"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed JSON"), std::string::npos) << message;
}

TEST(Descriptor, UnknownKeysAreRefusedByName) {
  json descriptor = minimal();
  descriptor["trails"] = 3;
  EXPECT_NE(refusal(descriptor).find("trails: unknown key"), std::string::npos);
  descriptor = minimal();
  descriptor["adapter"] = {{"states_per_egde", 10}};
  EXPECT_NE(refusal(descriptor).find("adapter.states_per_egde: unknown key"), std::string::npos);
  descriptor = minimal();
  descriptor["planners"][0]["parameter"] = json::object();
  EXPECT_NE(refusal(descriptor).find("planners[0].parameter: unknown key"), std::string::npos);
  descriptor = minimal();
  descriptor["planner_defaults"] = {{"bitstar", {{"params", json::object()}}}};
  EXPECT_NE(refusal(descriptor).find("planner_defaults.bitstar.params"), std::string::npos);
}

TEST(Descriptor, SamplingDistributionIsBothOrNeitherAndInRange) {
  json descriptor = minimal();
  descriptor["adapter"] = {{"sampler_full_share", 0.1}};
  std::string message = refusal(descriptor);
  EXPECT_NE(message.find("both or neither"), std::string::npos) << message;
  descriptor["adapter"] = {{"sampler_full_share", 0.1}, {"sampler_rest_fraction", 1.5}};
  message = refusal(descriptor);
  EXPECT_NE(message.find("adapter.sampler_rest_fraction: must be at most 1, got 1.5"),
            std::string::npos)
      << message;
  descriptor["adapter"] = {{"sampler_full_share", 0.1}, {"sampler_rest_fraction", 0.2}};
  EXPECT_EQ(refusal(descriptor), "");
  ScratchDirectory scratch;
  const std::string path = scratch / "descriptor.json";
  testing::writeText(path, descriptor.dump());
  const Experiment experiment = resolveDescriptor(path);  // owns what the reference reads
  const auto& distribution = experiment.configs.at(0).adapter.sampler.distribution;
  ASSERT_TRUE(distribution);
  EXPECT_DOUBLE_EQ(distribution->restFraction, 0.2);
  // Left out: the problem's system decides (unset here, resolved by the setup).
  EXPECT_FALSE(
      resolveDescriptor(testing::dataFile("tiny.json")).configs.at(0).adapter.sampler.distribution);
}

TEST(Descriptor, TrialsMustBePositiveIntegers) {
  for (const json& value : {json(0), json(-1), json(1.5), json("2")}) {
    json descriptor = minimal();
    descriptor["trials"] = value;
    const std::string message = refusal(descriptor);
    EXPECT_NE(message.find("trials: must be an integer"), std::string::npos) << message;
    EXPECT_NE(message.find(value.dump()), std::string::npos) << message;
  }
}

TEST(Descriptor, TimeMustBePositive) {
  for (const json& value : {json(0), json(-2.0), json("2"), json(nullptr)}) {
    json descriptor = minimal();
    descriptor["time"] = value;
    EXPECT_NE(refusal(descriptor).find("time:"), std::string::npos) << value;
  }
  json descriptor = minimal();
  descriptor["cost_resolution"] = 0.5;
  EXPECT_NE(refusal(descriptor).find("cost_resolution: must not exceed"), std::string::npos);
}

TEST(Descriptor, UnknownPlannerIsRefusedWithTheKnownNames) {
  json descriptor = minimal();
  descriptor["planners"][0]["planner"] = "bitstra";
  const std::string message = refusal(descriptor);
  EXPECT_NE(message.find("planners[0].planner: unknown planner \"bitstra\""), std::string::npos)
      << message;
  EXPECT_NE(message.find("abitstar"), std::string::npos) << message;
}

TEST(Descriptor, UnknownParameterOrRefusedValueNamesTheConfiguration) {
  json descriptor = minimal();
  descriptor["planners"][0]["parameters"] = {{"samples_per_bach", 100}};
  std::string message = refusal(descriptor);
  EXPECT_NE(message.find("planners[0] (label 'BIT*')"), std::string::npos) << message;
  EXPECT_NE(message.find("samples_per_bach"), std::string::npos) << message;
  descriptor["planners"][0]["parameters"] = {{"samples_per_batch", "many"}};
  message = refusal(descriptor);
  EXPECT_NE(message.find("many"), std::string::npos) << message;
  descriptor["planners"][0]["parameters"] = {{"samples_per_batch", json::array()}};
  message = refusal(descriptor);
  EXPECT_NE(message.find("parameters.samples_per_batch: must be a string"), std::string::npos)
      << message;
}

TEST(Descriptor, LabelsMustBeUniqueAndPlannersGiven) {
  json descriptor = minimal();
  descriptor["planners"].push_back({{"planner", "abitstar"}, {"label", "BIT*"}});
  EXPECT_NE(refusal(descriptor).find("planners[1].label: duplicate label"), std::string::npos);
  descriptor = minimal();
  descriptor["planners"] = json::array();
  EXPECT_NE(refusal(descriptor).find("planners: must be a non-empty list"), std::string::npos);
  descriptor = minimal();
  descriptor.erase("problem");
  EXPECT_NE(refusal(descriptor).find("problem: required"), std::string::npos);
}

TEST(Descriptor, BadProblemNamesTheProblemFile) {
  json descriptor = minimal();
  descriptor["problem"] = "no_such.problem.json";
  const std::string message = refusal(descriptor);
  EXPECT_NE(message.find("no_such.problem.json"), std::string::npos) << message;
}

// Every descriptor of experiments/paper, baselines, ablations, components and headline
// resolves, names only registered planners, and each of its configurations builds.
TEST(Descriptor, PaperBaselineAndAblationDescriptorsAreValid) {
  namespace fs = std::filesystem;
  const auto names = algorithms::plannerNames();
  int checked = 0;
  for (const char* folder : {"paper", "baselines", "ablations", "components", "headline"}) {
    const fs::path root = fs::path(BTIT_SOURCE_DIR) / "experiments" / folder;
    for (const auto& entry : fs::directory_iterator(root)) {
      if (entry.path().extension() != ".json") continue;
      SCOPED_TRACE(entry.path().string());
      std::ifstream file(entry.path());
      json descriptor = json::parse(file);
      for (const auto& config : descriptor["planners"]) {
        EXPECT_NE(std::find(names.begin(), names.end(), config["planner"]), names.end())
            << config["label"];
      }
      descriptor["problem"] =
          (entry.path().parent_path() / descriptor["problem"].get<std::string>()).string();
      EXPECT_EQ(refusal(descriptor), "");
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);  // 33 descriptors when written: a missing folder must not pass
}

}  // namespace
}  // namespace btit::runner
