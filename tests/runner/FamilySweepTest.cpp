// Family sweeps: a descriptor whose problem is a world family, every (world, trial) a trial of its
// own that records its world, resumable, shardable, refused when the generator has changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <set>
#include <tuple>

#include "RunnerTestSupport.h"
#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "common/Error.h"
#include "environments/WorldFamilies.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Seeds.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::btit;
using testing::ScratchDirectory;
using testing::shell;

json sweep() {
  return {{"name", "sweep"},
          {"problem",
           {{"family", "passages"},
            {"system", "double_integrator_2d"},
            {"parameters", {1.2, 2.0}},
            {"worlds", 2},
            {"first_seed", 5}}},
          {"planners",
           {{{"planner", "btitstar"}, {"label", "BTIT*"}},
            {{"planner", "abitstar"}, {"label", "ABIT*"}}}},
          {"trials", 1},
          {"time", 0.1},
          {"seed", 3}};
}

std::string written(const ScratchDirectory& scratch, const json& descriptor) {
  const std::string path = scratch / "sweep.json";
  testing::writeText(path, descriptor.dump());
  return path;
}

// The message a sweep descriptor, its problem changed by edit, is refused with by resolving
// and validating it (written into a scratch directory of its own), or "" when it is accepted.
std::string refusalOf(json descriptor, const std::function<void(json&)>& edit) {
  ScratchDirectory scratch;
  edit(descriptor["problem"]);
  try {
    validateExperiment(resolveDescriptor(written(scratch, descriptor)), "sweep.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

void expectRefusal(const json& descriptor, const std::function<void(json&)>& edit,
                   const std::string& part) {
  const std::string message = refusalOf(descriptor, edit);
  EXPECT_NE(message.find(part), std::string::npos) << "wanted: " << part << "\ngot: " << message;
}

TEST(FamilySweep, ResolvesToItsWorldsInParameterMajorOrder) {
  ScratchDirectory scratch;
  const Experiment experiment = resolveDescriptor(written(scratch, sweep()));
  ASSERT_TRUE(experiment.family.has_value());
  EXPECT_EQ(experiment.family->dimension, 2);
  ASSERT_EQ(experiment.units.size(), 4u);
  EXPECT_EQ(experiment.trialsPerConfiguration(), 4);
  const double parameters[] = {1.2, 1.2, 2.0, 2.0};
  const std::uint64_t seeds[] = {5, 6, 5, 6};
  const json& generated = experiment.resolved["problem"]["generated"];
  ASSERT_EQ(generated.size(), 4u);
  for (std::size_t u = 0; u < 4; ++u) {
    const FamilyUnit& unit = experiment.units[u];
    EXPECT_EQ(unit.parameter, parameters[u]);
    EXPECT_EQ(unit.seed, seeds[u]);
    const environments::FamilyWorld world =
        environments::generateFamilyWorld("passages", 2, unit.parameter, unit.seed, "t");
    EXPECT_EQ(unit.digest, environments::familyWorldDigest(world));
    EXPECT_EQ(generated[u]["digest"], unit.digest) << "the resolved descriptor records it";
    EXPECT_EQ(unit.problem["world"], environments::worldToJson(world.world));
    EXPECT_EQ(unit.problem["start"], json({world.start[0], world.start[1], 0.0, 0.0}));
    EXPECT_EQ(experiment.unitOf(static_cast<long>(u) + 4), &experiment.units[u])
        << "trial index t is repetition t / 4 on world t mod 4";
  }
  validateExperiment(experiment, "sweep.json");
}

TEST(FamilySweep, AReadBackExperimentRegeneratesItsWorldsAndChecksTheirDigests) {
  ScratchDirectory scratch;
  const Experiment resolved = resolveDescriptor(written(scratch, sweep()));
  const Experiment read = experimentFromResolved(resolved.resolved, "descriptor.json");
  ASSERT_EQ(read.units.size(), 4u);
  EXPECT_TRUE(read.units[1].problem.is_null());
  EXPECT_EQ(trialProblem(read, 1), resolved.units[1].problem);
  json tampered = resolved.resolved;
  tampered["problem"]["generated"][1]["digest"] = "0000000000000000";
  const Experiment stale = experimentFromResolved(tampered, "descriptor.json");
  try {
    trialProblem(stale, 5);
    FAIL() << "a world whose digest changed was used";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("this btit generates other worlds"), std::string::npos)
        << error.what();
  }
  json reordered = resolved.resolved;
  std::swap(reordered["problem"]["generated"][0], reordered["problem"]["generated"][2]);
  EXPECT_THROW(experimentFromResolved(reordered, "descriptor.json"), InputError);
}

TEST(FamilySweep, BadSweepsAreRefusedByFieldAndValue) {
  const auto refusal = [](const std::function<void(json&)>& edit) {
    return refusalOf(sweep(), edit);
  };
  const auto refuses = [](const std::function<void(json&)>& edit, const std::string& part) {
    expectRefusal(sweep(), edit, part);
  };
  refuses([](json& p) { p["world"] = "x.json"; }, "problem.world: unknown key");
  refuses([](json& p) { p["family"] = "maze"; }, "problem.family: unknown family 'maze'");
  refuses([](json& p) { p["family"] = 3; }, "problem.family: must be a family name, got 3");
  refuses([](json& p) { p.erase("system"); }, "problem.system: required");
  refuses([](json& p) { p["system"] = "unicycle"; }, "problem.system");
  refuses([](json& p) { p["dimension"] = 3; }, "problem.dimension: must be the system's");
  refuses([](json& p) { p["parameters"] = json::array(); }, "problem.parameters: must be a non");
  refuses(
      [](json& p) {
        p["parameters"] = {1.2, 9.0};
      },
      "problem.parameters[1]: must be a passage width (m) in [0.4, 4]");
  refuses([](json& p) { p["parameters"] = {1.2, "wide"}; }, "problem.parameters[1]");
  refuses([](json& p) { p["parameters"] = {1.2, 1.2}; }, "problem.parameters[1]: repeats");
  refuses([](json& p) { p["worlds"] = 0; }, "problem.worlds: must be an integer in [1, 1000]");
  refuses([](json& p) { p["worlds"] = 2.5; }, "problem.worlds");
  refuses(
      [](json& p) {
        p["worlds"] = 501;
        p["parameters"] = {1.0, 2.0};
      },
      "501 worlds x 2 values exceed the 1000 worlds of one sweep");
  refuses([](json& p) { p["first_seed"] = 4294967295LL; }, "problem.first_seed: must be");
  refuses([](json& p) { p["first_seed"] = -1; }, "problem.first_seed");
  refuses([](json& p) { p["generated"] = json::array(); }, "problem.generated: is written by btit");
  // Passages exactly as wide as the robot: no world can be drawn, and the value is named.
  refuses(
      [](json& p) {
        p["parameters"] = {1.2, 0.4};
      },
      "problem.parameters[1]: passages in 2D at 0.4, seed 5: 100 draws");
  EXPECT_EQ(refusal([](json& p) { p["first_seed"] = 0; }), "");
}

TEST(FamilySweep, ASystemOfOnesOwnSweepsFromAFileOrInlineWithItsStateBounds) {
  ScratchDirectory scratch;
  const std::string systemFile =
      std::string(BTIT_SOURCE_DIR) + "/environments/systems/triple_integrator_2d.system.json";
  testing::writeText(scratch / "jerk.system.json", testing::readText(systemFile));
  const environments::FamilyWorld first =
      environments::generateFamilyWorld("passages", 2, 2.0, 5, "t");
  const json bounds = {
      {"lower", {first.world.lower[0], first.world.lower[1], -2.0, -2.0, -3.0, -3.0}},
      {"upper", {first.world.upper[0], first.world.upper[1], 2.0, 2.0, 3.0, 3.0}}};
  json descriptor = sweep();
  descriptor["problem"]["system"] = "jerk.system.json";  // relative to the descriptor
  descriptor["problem"]["parameters"] = {2.0};
  descriptor["problem"]["state_bounds"] = bounds;
  descriptor["planners"] = {{{"planner", "btitstar"}, {"label", "BTIT*"}}};
  const Experiment experiment = resolveDescriptor(written(scratch, descriptor));
  const json object = algorithms::systemToJson(algorithms::loadSystemFile(systemFile));
  EXPECT_EQ(experiment.resolved["problem"]["system"], object) << "the system file is inlined";
  EXPECT_EQ(experiment.resolved["problem"]["state_bounds"], bounds);
  ASSERT_EQ(experiment.units.size(), 2u);
  for (const FamilyUnit& unit : experiment.units) {
    EXPECT_EQ(unit.problem["system"], object);
    EXPECT_EQ(unit.problem["state_bounds"], bounds);
    EXPECT_EQ(unit.problem["start"].size(), 6u) << "at rest in the system's 6 coordinates";
  }
  validateExperiment(experiment, "sweep.json");

  // The resolved descriptor stands alone: read back with the file gone, the same problems.
  std::filesystem::remove(scratch / "jerk.system.json");
  const Experiment read = experimentFromResolved(experiment.resolved, "descriptor.json");
  EXPECT_EQ(trialProblem(read, 1), experiment.units[1].problem);
  const algorithms::Problem problem = algorithms::parseProblem(trialProblem(read, 1), "t", ".");
  EXPECT_EQ(problem.system.name, "triple_integrator_2d");
  EXPECT_EQ(problem.system.upper[5], 3.0) << "the sweep's state bounds";
  EXPECT_EQ(problem.system.upper[0], first.world.upper[0]);

  // The same system inline runs: a trial per world, each recording its world.
  descriptor["problem"]["system"] = object;
  const std::string path = written(scratch, descriptor);
  const auto run = shell(btit("run '" + path + "' --out '" + (scratch / "run") + "' --jobs 1"));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto records = testing::trialRecords(scratch / "run");
  ASSERT_EQ(records.size(), 2u);
  std::set<std::uint64_t> seeds;
  for (const auto& record : records) {
    EXPECT_EQ(record["world"]["family"], "passages");
    EXPECT_NE(record["status"], "crashed") << record.dump();
    seeds.insert(record["world"]["seed"].get<std::uint64_t>());
  }
  EXPECT_EQ(seeds, (std::set<std::uint64_t>{5, 6}));

  // Refused by field: no state bounds for a system that has none of its own; a bad object.
  const auto refuses = [&](const std::function<void(json&)>& edit, const std::string& part) {
    expectRefusal(descriptor, edit, part);
  };
  refuses([](json& p) { p.erase("state_bounds"); }, "problem.state_bounds: is required");
  refuses([](json& p) { p["system"]["R"] = {{1, 0}, {0, -1}}; }, "problem.system");
  refuses([](json& p) { p["system"] = "missing.system.json"; }, "problem.system: ");
  refuses([](json& p) { p["state_bounds"]["upper"] = {1.0}; }, "state_bounds.upper");
  EXPECT_EQ(refusalOf(descriptor, [](json&) {}), "");
}

// What identifies a trial, whichever process, shard or run recorded it.
std::set<std::tuple<std::string, long, std::uint32_t, std::string>> trialSet(
    const std::vector<json>& records) {
  std::set<std::tuple<std::string, long, std::uint32_t, std::string>> set;
  for (const auto& record : records) {
    set.insert({record["label"].get<std::string>(), record["trial"].get<long>(),
                record["seed"].get<std::uint32_t>(), record["world"].dump()});
  }
  return set;
}

TEST(FamilySweep, EveryTrialRecordsItsWorldAndShardsMergeIntoTheWholeSweep) {
  ScratchDirectory scratch;
  const std::string descriptor = written(scratch, sweep());
  const Experiment experiment = resolveDescriptor(descriptor);
  const std::string whole = scratch / "whole";
  const auto run = shell(btit("run '" + descriptor + "' --out '" + whole + "' --jobs 2"));
  ASSERT_EQ(run.status, 0) << run.err;
  const auto records = testing::trialRecords(whole);
  ASSERT_EQ(records.size(), 8u) << "2 configurations x 4 worlds x 1 trial";
  std::set<std::tuple<std::string, double, std::uint64_t>> worlds;
  for (const auto& record : records) {
    const long trial = record["trial"].get<long>();
    const FamilyUnit& unit = *experiment.unitOf(trial);
    EXPECT_EQ(record["world"],
              json({{"family", "passages"}, {"parameter", unit.parameter}, {"seed", unit.seed}}));
    EXPECT_EQ(record["seed"].get<std::uint32_t>(),
              deriveSeed(3, record["label"].get<std::string>(), trial))
        << "seeds derived as for any experiment";
    EXPECT_NE(record["status"], "crashed") << record.dump();
    worlds.insert({record["label"].get<std::string>(), unit.parameter, unit.seed});
  }
  EXPECT_EQ(worlds.size(), 8u) << "each configuration on each world";

  // Shards of the same sweep merge into the same trials.
  for (const char* shard : {"1/2", "2/2"}) {
    const auto part = shell(btit("run '" + descriptor + "' --out '" + (scratch / "part") +
                                 std::string(shard).substr(0, 1) + "' --jobs 2 --shard " + shard));
    ASSERT_EQ(part.status, 0) << part.err;
  }
  const auto merged = shell(btit("merge '" + (scratch / "part1") + "' '" + (scratch / "part2") +
                                 "' --out '" + (scratch / "merged") + "'"));
  ASSERT_EQ(merged.status, 0) << merged.err;
  EXPECT_NE(merged.err.find("(8 in the experiment)"), std::string::npos) << merged.err;
  EXPECT_EQ(trialSet(testing::trialRecords(scratch / "merged")), trialSet(records));
  // btit status counts a sweep's trials over its worlds: complete, and one shard alone is not.
  EXPECT_EQ(shell(btit("status '" + whole + "'")).status, 0);
  EXPECT_EQ(shell(btit("status '" + (scratch / "part1") + "' --shard 1/2")).status, 0);
  EXPECT_EQ(shell(btit("status '" + (scratch / "part1") + "' --shard 1/1")).status, 1);

  // More trials per world grow the directory and keep what it holds.
  const auto grown = shell(btit("run '" + descriptor + "' --out '" + whole + "' --trials 2"));
  ASSERT_EQ(grown.status, 0) << grown.err;
  EXPECT_NE(grown.err.find("ran 8 trials"), std::string::npos) << grown.err;
  const auto all = testing::trialRecords(whole);
  ASSERT_EQ(all.size(), 16u);
  EXPECT_EQ(trialSet(std::vector<json>(all.begin(), all.begin() + 8)), trialSet(records));

  // A directory whose worlds were drawn by another generator is another experiment.
  json stored = json::parse(testing::readText(whole + "/descriptor.json"));
  stored["problem"]["generated"][0]["digest"] = "0123456789abcdef";
  testing::writeText(whole + "/descriptor.json", stored.dump(2));
  const auto refused = shell(btit("run '" + descriptor + "' --out '" + whole + "' --trials 2"));
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("digest"), std::string::npos) << refused.err;
}

TEST(FamilySweep, TheWorldCommandWritesTheProblemATrialPlansOn) {
  ScratchDirectory scratch;
  const Experiment experiment = resolveDescriptor(written(scratch, sweep()));
  const FamilyUnit& unit = experiment.units[3];
  const auto made = shell(
      btit("world --family passages --parameter 2 --seed 6 -o '" + (scratch / "w.json") + "'"));
  ASSERT_EQ(made.status, 0) << made.err;
  const json line = json::parse(made.out);
  EXPECT_EQ(line["digest"], unit.digest);
  EXPECT_EQ(line["discarded"], unit.discarded);
  json problem = json::parse(testing::readText(scratch / "w.problem.json"));
  EXPECT_EQ(problem["world"], "w.json");
  problem["world"] = json::parse(testing::readText(scratch / "w.json"));
  EXPECT_EQ(problem, unit.problem);
  // A system of one's own has no default bounds for the problem it would write: refused, and
  // nothing written.
  const auto own = shell(btit("world --family passages --parameter 2 --seed 6 --system '" +
                              std::string(BTIT_SOURCE_DIR) +
                              "/environments/systems/triple_integrator_2d.system.json' -o '" +
                              (scratch / "own.json") + "'"));
  EXPECT_EQ(own.status, 2) << own.err;
  EXPECT_NE(own.err.find("is not a built-in system"), std::string::npos) << own.err;
  EXPECT_FALSE(std::filesystem::exists(scratch / "own.json"));
}

}  // namespace
}  // namespace btit::runner
