// Results directories: only whole lines survive, and another experiment's results are never
// touched.
#include <gtest/gtest.h>

#include <filesystem>

#include "RunnerTestSupport.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/ResultsDirectory.h"

namespace btit::runner {
namespace {

using nlohmann::json;
using testing::ScratchDirectory;

json resolvedTiny() {
  return resolveDescriptor(testing::dataFile("tiny.json")).resolved;
}

TEST(ResultsDirectory, CreatesDescriptorAndVersionAndAppendsWholeLines) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  {
    ResultsDirectory results(out, resolvedTiny());
    results.append({{"label", "BIT*"}, {"trial", 0}});
    results.append({{"label", "BIT*"}, {"trial", 1}});
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/descriptor.json"));
  const json version = json::parse(testing::readText(out + "/version.json"));
  EXPECT_TRUE(version.contains("btit"));
  EXPECT_TRUE(version.contains("git_describe_build"));
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
  ResultsDirectory again(out, resolvedTiny());
  EXPECT_EQ(again.finished().size(), 2u);
  EXPECT_TRUE(again.finished().count({"BIT*", 1}));
}

TEST(ResultsDirectory, ResumeTruncatesAPartialLastLine) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  {
    ResultsDirectory results(out, resolvedTiny());
    results.append({{"label", "BIT*"}, {"trial", 0}});
  }
  const std::string whole = testing::readText(out + "/trials.jsonl");
  testing::writeText(out + "/trials.jsonl", whole + "{\"label\":\"BIT*\",\"tri");
  EXPECT_EQ(readTrials(out + "/trials.jsonl").size(), 1u) << "readers skip the partial line";
  {
    ResultsDirectory results(out, resolvedTiny());
    EXPECT_EQ(testing::readText(out + "/trials.jsonl"), whole);
    results.append({{"label", "BIT*"}, {"trial", 1}});
  }
  EXPECT_EQ(testing::trialRecords(out).size(), 2u);
}

TEST(ResultsDirectory, RefusesADifferentExperimentAndTouchesNothing) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  {
    ResultsDirectory results(out, resolvedTiny());
    results.append({{"label", "BIT*"}, {"trial", 0}});
  }
  testing::writeText(out + "/trials.jsonl", testing::readText(out + "/trials.jsonl") + "{\"par");
  const std::string before = testing::readText(out + "/trials.jsonl");
  json other = resolvedTiny();
  other["time"] = other["time"].get<double>() * 2.0;
  other["trials"] = other["trials"].get<long>() + 3;  // growing is allowed; a new time is not
  const std::string descriptorBefore = testing::readText(out + "/descriptor.json");
  try {
    ResultsDirectory refused(out, other);
    FAIL() << "accepted a different experiment";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("descriptor.json"), std::string::npos) << message;
    EXPECT_NE(message.find("/time"), std::string::npos) << message;
    EXPECT_EQ(message.find("/trials"), std::string::npos) << message;
  }
  EXPECT_EQ(testing::readText(out + "/trials.jsonl"), before) << "not even the partial line";
  EXPECT_EQ(testing::readText(out + "/descriptor.json"), descriptorBefore);
}

TEST(ResultsDirectory, MoreTrialsGrowTheDirectoryAndItsDescriptorSaysSo) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  const json tiny = resolvedTiny();
  const long trials = tiny.at("trials").get<long>();
  {
    ResultsDirectory results(out, tiny);
    results.append({{"label", "BIT*"}, {"trial", 0}});
  }
  json more = tiny;
  more["trials"] = trials + 4;
  {
    ResultsDirectory grown(out, more);
    EXPECT_EQ(grown.finished().size(), 1u) << "the finished trial stays finished";
    grown.append({{"label", "BIT*"}, {"trial", trials + 3}});
  }
  json recorded = json::parse(testing::readText(out + "/descriptor.json"));
  EXPECT_EQ(recorded.at("trials").get<long>(), trials + 4);
  recorded["trials"] = trials;
  EXPECT_EQ(recorded, tiny) << "only the count changed";
  // Fewer trials: the run does the first ones; the descriptor keeps the larger count.
  json fewer = tiny;
  fewer["trials"] = 1;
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
  EXPECT_THROW(ResultsDirectory(scratch.path(), resolvedTiny()), InputError);
  EXPECT_FALSE(std::filesystem::exists(scratch / "descriptor.json"));
}

TEST(ResultsDirectory, RefusesAMalformedOrDuplicatedRecord) {
  ScratchDirectory scratch;
  const std::string out = scratch / "out";
  { ResultsDirectory results(out, resolvedTiny()); }
  testing::writeText(out + "/trials.jsonl", "{\"label\":\"BIT*\",\"trial\":0}\nnot json\n");
  EXPECT_THROW(ResultsDirectory(out, resolvedTiny()), InputError);
  testing::writeText(out + "/trials.jsonl",
                     "{\"label\":\"BIT*\",\"trial\":0}\n{\"label\":\"BIT*\",\"trial\":0}\n");
  EXPECT_THROW(ResultsDirectory(out, resolvedTiny()), InputError);
}

}  // namespace
}  // namespace btit::runner
