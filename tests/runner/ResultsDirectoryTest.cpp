// Results directories: only whole lines survive (a torn one is set aside), every record is a
// trial of the experiment, another experiment's results are never touched, and one writer at a
// time holds the directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "RecordExamples.h"
#include "RunnerTestSupport.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/ResultsDirectory.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::exampleRecord;
using testing::ScratchDirectory;

Experiment tiny() {
  return resolveDescriptor(testing::dataFile("tiny.json"));
}

std::string line(const json& record) {
  return record.dump() + "\n";
}

// The message of the InputError that opening out for experiment throws ("" when none).
std::string refusal(const std::string& out, const Experiment& experiment) {
  try {
    ResultsDirectory results(out, experiment);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ResultsDirectory, CreatesDescriptorAndVersionAndAppendsWholeLines) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const Experiment experiment = tiny();
  {
    ResultsDirectory results(out, experiment);
    results.append(exampleRecord(experiment, 0, 0));
    results.append(exampleRecord(experiment, 0, 1));
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/descriptor.json"));
  const json version = json::parse(testing::readText(out + "/version.json"));
  EXPECT_TRUE(version.contains("btit"));
  EXPECT_TRUE(version.contains("git_describe_build"));
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
  ResultsDirectory again(out, experiment);
  EXPECT_EQ(again.finished().size(), 2u);
  EXPECT_TRUE(again.finished().count({"BIT*", 1}));
}

TEST(ResultsDirectory, ResumeSetsATornLastLineAsideAndReportsIt) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const Experiment experiment = tiny();
  {
    ResultsDirectory results(out, experiment);
    results.append(exampleRecord(experiment, 0, 0));
  }
  const std::string whole = testing::readText(out + "/trials.jsonl");
  const std::string torn = line(exampleRecord(experiment, 0, 1)).substr(0, 40);
  testing::writeText(out + "/trials.jsonl", whole + torn);
  EXPECT_EQ(readTrials(out + "/trials.jsonl", experiment).size(), 1u)
      << "readers skip the torn line";
  {
    ResultsDirectory results(out, experiment);
    EXPECT_EQ(testing::readText(out + "/trials.jsonl"), whole);
    EXPECT_EQ(testing::readText(out + "/" + kTornFile), torn + "\n") << "kept, not lost";
    ASSERT_EQ(results.notes().size(), 1u);
    EXPECT_NE(results.notes()[0].find(kTornFile), std::string::npos) << results.notes()[0];
    results.append(exampleRecord(experiment, 0, 1));
  }
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
}

TEST(ResultsDirectory, RefusesADifferentExperimentAndTouchesNothing) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const Experiment experiment = tiny();
  {
    ResultsDirectory results(out, experiment);
    results.append(exampleRecord(experiment, 0, 0));
  }
  ::unlink((out + "/" + kLockFile).c_str());
  testing::writeText(out + "/trials.jsonl", testing::readText(out + "/trials.jsonl") + "{\"par");
  const std::string before = testing::readText(out + "/trials.jsonl");
  Experiment other = tiny();
  other.resolved["time"] = other.resolved["time"].get<double>() * 2.0;
  other.resolved["trials"] = other.resolved["trials"].get<long>() + 3;  // growing is allowed
  const std::string descriptorBefore = testing::readText(out + "/descriptor.json");
  const std::string message = refusal(out, other);
  EXPECT_NE(message.find("descriptor.json"), std::string::npos) << message;
  EXPECT_NE(message.find("/time"), std::string::npos) << message;
  EXPECT_EQ(message.find("/trials"), std::string::npos) << message;
  EXPECT_EQ(testing::readText(out + "/trials.jsonl"), before) << "not even the torn line";
  EXPECT_EQ(testing::readText(out + "/descriptor.json"), descriptorBefore);
  EXPECT_FALSE(std::filesystem::exists(out + "/" + kLockFile)) << "not even a lock file";
  EXPECT_FALSE(std::filesystem::exists(out + "/" + kTornFile));
}

TEST(ResultsDirectory, MoreTrialsGrowTheDirectoryAndItsDescriptorSaysSo) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const Experiment experiment = tiny();
  const long trials = experiment.trials;
  {
    ResultsDirectory results(out, experiment);
    results.append(exampleRecord(experiment, 0, 0));
  }
  Experiment more = experiment;
  more.trials = trials + 4;
  more.resolved["trials"] = trials + 4;
  {
    ResultsDirectory grown(out, more);
    EXPECT_EQ(grown.finished().size(), 1u) << "the finished trial stays finished";
    grown.append(exampleRecord(more, 0, trials + 3));
  }
  json recorded = json::parse(testing::readText(out + "/descriptor.json"));
  EXPECT_EQ(recorded.at("trials").get<long>(), trials + 4);
  recorded["trials"] = trials;
  EXPECT_EQ(recorded, experiment.resolved) << "only the count changed";
  // Fewer trials: the run does the first ones; the descriptor keeps the larger count, and the
  // records beyond the smaller count are still trials of the experiment.
  Experiment fewer = experiment;
  fewer.trials = 1;
  fewer.resolved["trials"] = 1;
  {
    ResultsDirectory again(out, fewer);
    EXPECT_EQ(again.finished().size(), 2u);
  }
  EXPECT_EQ(json::parse(testing::readText(out + "/descriptor.json")).at("trials").get<long>(),
            trials + 4);
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
}

TEST(ResultsDirectory, RefusesAnUnrelatedNonEmptyDirectory) {
  ScratchDirectory scratch;
  testing::writeText(scratch / "notes.txt", "mine");
  EXPECT_NE(refusal(scratch.path(), tiny()).find("not a btit results directory"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(scratch / "descriptor.json"));
  EXPECT_FALSE(std::filesystem::exists(scratch / kLockFile));
}

TEST(ResultsDirectory, RefusesEveryRecordThatIsNotATrialOfTheExperiment) {
  const Experiment experiment = tiny();
  const json good = exampleRecord(experiment, 1, 1);
  const auto with = [&](const std::string& key, const json& value) {
    json record = good;
    record[key] = value;
    return line(record);
  };
  json without = good;
  without.erase("status");
  json onlyLabelAndTrial = {{"label", "BIT*"}, {"trial", 0}};
  json badImprovement = good;
  badImprovement["improvements"][0]["cost"] = "cheap";
  // (trials.jsonl text, what the message names)
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {line(good) + "not json\n", {"trials.jsonl:2", "malformed record"}},
      {line(good) + line(good), {"trials.jsonl:2", "twice", "line 1"}},
      {line(good) + "\n", {"trials.jsonl:2", "empty line"}},
      {line(onlyLabelAndTrial), {"trials.jsonl:1", "planner", "missing"}},
      {line(without), {"trials.jsonl:1", "status", "missing"}},
      {with("label", "EIT*"), {"label", "\"EIT*\"", "not a configuration", "BIT*, ABIT*"}},
      {with("planner", "bitstar"), {"planner", "abitstar", "bitstar"}},
      {with("trial", 99), {"trial", "0 to 1", "99"}},
      {with("trial", -1), {"trial", "at least 0", "-1"}},
      {with("trial", "1"), {"trial", "must be an integer", "\"1\""}},
      {with("trial", 18446744073709551615ULL), {"trial", "0 to 1"}},
      {with("time_limit", 9.0), {"time_limit", "0.2", "9.0"}},
      {with("status", "done"), {"status", "solved, unsolved, crashed, overran", "\"done\""}},
      {with("colour", "blue"), {"colour", "unknown field"}},
      {with("wall_time", nullptr), {"wall_time", "must be a number", "null"}},
      {line(badImprovement), {"improvements[0].cost", "a number or null", "\"cheap\""}},
      {"{\"label\":\"BIT*\",\"label\":\"ABIT*\"}\n", {"trials.jsonl:1", "label", "duplicate"}},
      {"[1,2]\n", {"trials.jsonl:1", "must be a JSON object"}},
  };
  for (const auto& [text, named] : cases) {
    ScratchDirectory scratch;
    const std::string out = scratch / "out";
    { ResultsDirectory results(out, experiment); }
    testing::writeText(out + "/trials.jsonl", text);
    const std::string message = refusal(out, experiment);
    EXPECT_FALSE(message.empty()) << "accepted " << text;
    for (const auto& part : named) {
      EXPECT_NE(message.find(part), std::string::npos) << part << " not in: " << message;
    }
    EXPECT_EQ(testing::readText(out + "/trials.jsonl"), text) << "a refused file stays as it was";
  }
}

TEST(ResultsDirectory, ATrialOfAFamilySweepRecordsTheWorldItsIndexPlansOn) {
  ScratchDirectory scratch;
  const json descriptor = {{"name", "sweep"},
                           {"problem",
                            {{"family", "passages"},
                             {"system", "double_integrator_2d"},
                             {"parameters", {1.2, 2.0}},
                             {"worlds", 1},
                             {"first_seed", 5}}},
                           {"planners", {{{"planner", "bitstar"}, {"label", "BIT*"}}}},
                           {"trials", 2},
                           {"time", 0.1},
                           {"seed", 3}};
  testing::writeText(scratch / "sweep.json", descriptor.dump());
  const Experiment experiment = resolveDescriptor(scratch / "sweep.json");
  ASSERT_EQ(experiment.trialsPerConfiguration(), 4) << "2 trials on each of 2 worlds";
  const std::string out = scratch / "out";
  { ResultsDirectory results(out, experiment); }
  std::string all;
  for (long trial = 0; trial < 4; ++trial) all += line(exampleRecord(experiment, 0, trial));
  testing::writeText(out + "/trials.jsonl", all);
  EXPECT_EQ(readTrials(out + "/trials.jsonl", experiment).size(), 4u);
  {
    ResultsDirectory results(out, experiment);
    EXPECT_EQ(results.finished().size(), 4u) << "resume finds every world's trials";
  }

  json wrongWorld = exampleRecord(experiment, 0, 1);
  wrongWorld["world"]["parameter"] = 1.2;  // trial 1 is on the 2.0 world
  json noWorld = exampleRecord(experiment, 0, 1);
  noWorld.erase("world");
  json pastTheWorlds = exampleRecord(experiment, 0, 3);
  pastTheWorlds["trial"] = 4;
  json fixed = exampleRecord(tiny(), 0, 1);
  fixed["world"] = exampleRecord(experiment, 0, 1)["world"];
  const std::pair<json, std::vector<std::string>> bad[] = {
      {wrongWorld, {"world", "trial 1 is on world", "\"parameter\":2.0", "1.2"}},
      {noWorld, {"world", "must say so"}},
      {pastTheWorlds, {"trial", "0 to 3", "got 4"}},
  };
  for (const auto& [record, expected] : bad) {
    testing::writeText(out + "/trials.jsonl", line(exampleRecord(experiment, 0, 0)) + line(record));
    const std::string message = refusal(out, experiment);
    EXPECT_NE(message.find("trials.jsonl:2"), std::string::npos) << message;
    for (const auto& part : expected) {
      EXPECT_NE(message.find(part), std::string::npos) << part << " in " << message;
    }
  }
  const std::string fixedOut = scratch / "fixed";
  { ResultsDirectory results(fixedOut, tiny()); }
  testing::writeText(fixedOut + "/trials.jsonl", line(fixed));
  const std::string message = refusal(fixedOut, tiny());
  EXPECT_NE(message.find("world: the experiment plans on one world"), std::string::npos) << message;
}

TEST(ResultsDirectory, OneWriterAtATimeAndAKilledHoldersLockDoesNotBlock) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const Experiment experiment = tiny();
  int ready[2];
  int release[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(release), 0);
  const pid_t holder = ::fork();
  if (holder == 0) {
    // The holder: opens (locks) the directory, says so, and waits to be killed.
    ResultsDirectory results(out, experiment);
    [[maybe_unused]] const ssize_t said = ::write(ready[1], "x", 1);
    char byte;
    [[maybe_unused]] const ssize_t heard = ::read(release[0], &byte, 1);
    std::_Exit(0);
  }
  char byte;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  const std::string message = refusal(out, experiment);
  EXPECT_NE(message.find(out), std::string::npos) << message;
  EXPECT_NE(message.find("PID " + std::to_string(holder)), std::string::npos) << message;
  EXPECT_NE(message.find("btit run"), std::string::npos) << message;
  EXPECT_THROW(DirectoryLock(out, "btit export-ompl", true), InputError);
  ::kill(holder, SIGKILL);
  int status = 0;
  ::waitpid(holder, &status, 0);
  // The kernel released the dead holder's lock; its PID, still in the file, blocks nothing.
  EXPECT_EQ(refusal(out, experiment), "");
  for (int fd : {ready[0], ready[1], release[0], release[1]}) ::close(fd);
}

}  // namespace
}  // namespace btit::runner
