// `btit plan --record` and `btit view` (docs/RECORDING.md): a recording replays the run it
// records, recording changes no plan, every planner can be recorded, and bad recordings are
// refused naming the file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "CliTestUtil.h"
#include "algorithms/recording/RecordingReader.h"
#include "experiments/cli/RecordingFile.h"

namespace btit::testing {
namespace {

using recording::Event;
using recording::EventType;

nlohmann::json readJson(const std::string& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

// What the tests read from a recording.
struct Summary {
  nlohmann::json header;
  std::map<EventType, std::size_t> counts;
  std::vector<double> incumbentCosts;
  std::vector<std::vector<std::uint32_t>> incumbentPaths;
  std::size_t validEdges = 0, invalidEdges = 0, firstMeeting = 0, firstIncumbent = 0;
  std::size_t stoppingChecks = 0, explainedChecks = 0;
  std::vector<std::vector<double>> states;
};

Summary summarise(const std::string& path) {
  const recording::Recording r(cli::readMaybeGzipFile(path), path);
  Summary s;
  s.header = r.header();
  std::size_t k = 0;
  r.forEach([&](const Event& e) {
    ++k;
    ++s.counts[e.type];
    switch (e.type) {
      case EventType::Vertex:
        if (s.states.size() <= e.a) s.states.resize(e.a + 1);
        s.states[e.a] = e.values;
        break;
      case EventType::Incumbent:
        s.incumbentCosts.push_back(e.x);
        s.incumbentPaths.push_back(e.ids);
        if (s.firstIncumbent == 0) s.firstIncumbent = k;
        break;
      case EventType::Meet:
        if (e.flag && s.firstMeeting == 0) s.firstMeeting = k;
        break;
      case EventType::Edge:
        ++(e.flag ? s.validEdges : s.invalidEdges);
        break;
      case EventType::CheckBefore:
      case EventType::CheckAfter:
        s.stoppingChecks += e.flag ? 1 : 0;
        s.explainedChecks += e.values.empty() ? 0 : 1;
        break;
      default:
        break;
    }
  });
  return s;
}

const std::string kPlan =
    "plan tests/algorithms/data/wall_gap_di_detour.problem.json --time 60 --seed 5 ";

// The run with --record takes the same decisions (batch-limited, so the clock decides
// nothing): same solution file. The recording holds that run: its incumbents are the run's
// improvements (costs exactly), each a path from the start (vertex 0) to the goal (vertex 1),
// its first meeting is the step right after its first incumbent, its batches are the run's,
// and both trees, edge results and explained termination checks are there.
TEST(Record, BtitstarRecordingHoldsTheRunAndChangesNoPlan) {
  ScratchDirectory scratch;
  const std::string plan =
      kPlan + "--planner btitstar --set max_batches=4 --set samples_per_batch=60 ";
  const std::string plain = scratch.path() + "/plain.json";
  const std::string recorded = scratch.path() + "/recorded.json";
  const std::string file = scratch.path() + "/run.btitrec";
  const CommandResult a = runBtit(plan + "--out '" + plain + "'");
  const CommandResult b = runBtit(plan + "--out '" + recorded + "' --record '" + file + "'");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.out.find("wrote " + file + " ("), std::string::npos) << b.out;
  const nlohmann::json x = readJson(plain), y = readJson(recorded);
  EXPECT_EQ(x.at("cost"), y.at("cost"));
  EXPECT_EQ(x.at("waypoints"), y.at("waypoints"));
  EXPECT_EQ(x.at("counters"), y.at("counters"));
  ASSERT_EQ(x.at("improvements").size(), y.at("improvements").size());

  const Summary s = summarise(file);
  EXPECT_EQ(s.header.at("planner"), "btitstar");
  EXPECT_EQ(s.header.at("recorded_as"), "search");
  EXPECT_EQ(s.header.at("problem").at("system"), "double_integrator_2d");
  EXPECT_EQ(s.header.at("problem").at("position_dimension"), 2);
  EXPECT_FALSE(s.header.at("problem").at("boxes").empty());
  const auto& improvements = y.at("improvements");
  ASSERT_GE(improvements.size(), 1u);
  ASSERT_EQ(s.incumbentCosts.size(), improvements.size());
  for (std::size_t k = 0; k < improvements.size(); ++k) {
    EXPECT_EQ(s.incumbentCosts[k], improvements[k].at("cost").get<double>()) << k;
    EXPECT_EQ(s.incumbentPaths[k].front(), 0u);
    EXPECT_EQ(s.incumbentPaths[k].back(), 1u);
  }
  EXPECT_EQ(s.firstMeeting, s.firstIncumbent + 1);
  // The final incumbent's vertices are the solution's waypoints.
  ASSERT_EQ(s.incumbentPaths.back().size(), y.at("waypoints").size());
  for (std::size_t k = 0; k < s.incumbentPaths.back().size(); ++k) {
    EXPECT_EQ(s.states.at(s.incumbentPaths.back()[k]),
              y.at("waypoints")[k].get<std::vector<double>>());
  }
  // Batch 0 (the roots' complete graph) and the 4 batches of samples.
  EXPECT_EQ(s.counts.at(EventType::Batch), 5u);
  EXPECT_EQ(s.counts.at(EventType::Vertex), 2u + 4u * 60u);
  EXPECT_GT(s.counts.at(EventType::Expand), 50u);
  EXPECT_GT(s.counts.at(EventType::Reach), 100u);
  EXPECT_GT(s.validEdges, 50u);
  EXPECT_GT(s.invalidEdges, 5u);
  EXPECT_EQ(s.counts.at(EventType::SearchStart), s.counts.at(EventType::SearchEnd));
  EXPECT_GE(s.stoppingChecks, 1u);
  EXPECT_GT(s.explainedChecks, 10u);  // the MEET phase of the paper's policy explains its checks
  EXPECT_EQ(s.header.at("trajectories").size(), improvements.size());
  EXPECT_GT(s.header.at("trajectories").back().at("positions").size(), 10u);
}

// EIT* reports its searches too, BTIT* with lazy edges its candidates; an OMPL planner is recorded
// as snapshots of its graph, with a planner that has batches (BIT*) and one that has none and
// reports its solution only at the end (RRTConnect). Each incumbent is a recorded improvement of
// the run.
TEST(Record, EitstarAndOmplPlannersAreRecorded) {
  ScratchDirectory scratch;
  struct Case {
    std::string args, recordedAs;
  };
  for (const Case& c : {Case{"--planner eitstar --set max_batches=3", "search"},
                        Case{"--planner btitstar --set max_batches=4 --set edge_evaluation=lazy "
                             "--set termination=meet-safe",
                             "search"},
                        Case{"--planner bitstar --time 0.5", "snapshots"},
                        Case{"--planner rrtconnect --time 0.5", "snapshots"}}) {
    const std::string file = scratch.path() + "/run.btitrec";
    const std::string out = scratch.path() + "/run.json";
    const CommandResult r =
        runBtit(kPlan + c.args + " --out '" + out + "' --record '" + file + "'");
    ASSERT_EQ(r.status, 0) << c.args << r.err;
    Summary s = summarise(file);
    EXPECT_EQ(s.header.at("recorded_as"), c.recordedAs) << c.args;
    EXPECT_GE(s.counts[EventType::Batch], 1u) << c.args;
    EXPECT_GT(s.counts[EventType::Vertex], 2u) << c.args;
    EXPECT_GT(s.counts[EventType::Reach], 2u) << c.args;
    ASSERT_GE(s.incumbentCosts.size(), 1u) << c.args;
    const nlohmann::json solution = readJson(out);
    EXPECT_EQ(s.incumbentCosts.front(),
              solution.at("improvements").front().at("cost").get<double>())
        << c.args;
    EXPECT_GE(s.firstMeeting, 1u) << c.args;
  }
}

// Not a recording, a damaged or cut stream, another version, too many files, a missing -o:
// exit status 2 naming the file or the option, and no page.
TEST(View, BadRecordingsAreRefusedNamingTheFileAndNoPageIsWritten) {
  ScratchDirectory scratch;
  const std::string good = scratch.path() + "/good.btitrec";
  ASSERT_EQ(
      runBtit(kPlan + "--planner btitstar --set max_batches=1 --record '" + good + "'").status, 0);
  const std::vector<std::uint8_t> stream = cli::readMaybeGzipFile(good);
  const auto write = [&](const std::string& name, const std::vector<std::uint8_t>& bytes) {
    const std::string path = scratch.path() + "/" + name;
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    return path;
  };
  std::vector<std::uint8_t> cut(stream.begin(), stream.end() - 7);
  std::vector<std::uint8_t> version = stream;
  version[8] = 9;
  std::vector<std::uint8_t> code = stream;
  const std::uint32_t headerLength =
      code[12] | (code[13] << 8) | (code[14] << 16) | (code[15] << 24);
  code[16 + headerLength] = 99;  // the first event's code
  const std::vector<std::uint8_t> gz = cli::gzipBytes(stream);
  const std::vector<std::uint8_t> truncatedGzip(gz.begin(), gz.begin() + gz.size() / 2);
  const std::string text = "{\"not\": \"a recording\"}";
  struct Case {
    std::string args, expected;
  };
  const std::string page = scratch.path() + "/page.html";
  // A FIFO is refused, not read forever (nothing ever writes to it).
  const std::string fifo = scratch.path() + "/fifo.btitrec";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<Case> cases = {
      {"view '" + scratch.path() + "/missing.btitrec' -o '" + page + "'",
       "missing.btitrec: cannot read the recording: No such file or directory"},
      {"view '" + scratch.path() + "' -o '" + page + "'",
       "cannot read the recording: it is a directory, not a regular file"},
      {"view '" + fifo + "' -o '" + page + "'",
       "fifo.btitrec: cannot read the recording: it is a FIFO, not a regular file"},
      {"view '" + write("text.json", {text.begin(), text.end()}) + "' -o '" + page + "'",
       "text.json: not a btit recording"},
      {"view '" + write("cut.btitrec", cli::gzipBytes(cut)) + "' -o '" + page + "'",
       "cut.btitrec: event"},
      {"view '" + write("version.btitrec", cli::gzipBytes(version)) + "' -o '" + page + "'",
       "version.btitrec: version: recording format version 9"},
      {"view '" + write("code.btitrec", cli::gzipBytes(code)) + "' -o '" + page + "'",
       "code.btitrec: event 0 at byte"},
      {"view '" + write("half.btitrec", truncatedGzip) + "' -o '" + page + "'",
       "half.btitrec: gzip stream"},
      {"view '" + good + "' '" + good + "' '" + good + "' '" + good + "' '" + good + "' -o '" +
           page + "'",
       "at most 4 recordings"},
      {"view '" + good + "'", "-o: required"},
      {"view -o '" + page + "'", "RECORDING: required"},
  };
  for (const Case& c : cases) {
    const CommandResult r = runBtit(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(page)) << c.args;
  }
  // And an unwritable --record is refused before planning.
  const CommandResult r = runBtit(kPlan + "--planner btitstar --record /nonexistent/dir/x.btitrec");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--record"), std::string::npos) << r.err;
}

// The page stands alone: its script and style inside, the recordings inside, nothing fetched.
TEST(View, PageIsSelfContained) {
  ScratchDirectory scratch;
  const std::string file = scratch.path() + "/run.btitrec";
  const std::string page = scratch.path() + "/page.html";
  ASSERT_EQ(
      runBtit(kPlan + "--planner btitstar --set max_batches=1 --record '" + file + "'").status, 0);
  const CommandResult r =
      runBtit("view '" + file + "' '" + file + "' -o '" + page + "' --title 'a <b>'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* outside : {"http://", "https://", "src=", "href=", "@import", "url("}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }
  EXPECT_NE(html.find("<title>a &lt;b&gt;</title>"), std::string::npos);
  std::size_t blocks = 0;
  const std::string block = "<script type=\"application/x-btit-recording\"";
  for (std::size_t at = html.find(block); at != std::string::npos; at = html.find(block, at + 1)) {
    ++blocks;
  }
  EXPECT_EQ(blocks, 2u);
  EXPECT_NE(html.find("window.btitView"), std::string::npos);
}

}  // namespace
}  // namespace btit::testing
