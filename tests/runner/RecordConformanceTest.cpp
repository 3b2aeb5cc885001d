// btit and the analysis tools check trial records alike: for a bad record of every kind (each
// field of experiments/trial_record.schema.json missing, of a wrong type, out of range; a
// record of another configuration, trial or budget; a trial twice), `btit
// export-ompl` (TrialRecord.cpp) and analysis/summarize.py (analysis/trial_records.py) both exit
// 2 with the same message, and neither prints "internal error" or a traceback.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "RecordExamples.h"
#include "RunnerTestSupport.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/TrialRecord.h"

namespace btit::testing {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

struct BadRecords {
  std::string name;
  std::string lines;  // the whole trials.jsonl
};

// After "PROGRAM: error: " (btit) or "PROGRAM: " (the Python tools): the message itself.
std::string message(const std::string& err, const std::string& prefix) {
  const auto at = err.find(prefix);
  std::string text = at == std::string::npos ? err : err.substr(at + prefix.size());
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::vector<BadRecords> cases(const runner::Experiment& experiment) {
  const json good = exampleRecord(experiment, 1, 1);
  const std::string first = exampleRecord(experiment, 0, 0).dump() + "\n";
  std::vector<BadRecords> all;
  const auto add = [&](const std::string& name, const json& record) {
    all.push_back({name, first + record.dump() + "\n"});
  };
  // Every field of the schema, missing (when required) and of a type it does not admit.
  const ordered_json schema = ordered_json::parse(runner::trialRecordSchemaText()).at("record");
  for (const auto& [key, spec] : schema.items()) {
    json record = good;
    if (spec.value("required", true)) {
      record.erase(key);
      add(key + " missing", record);
    }
    record = good;
    record[key] = json::array({json::array()});  // an array of arrays: no field admits it
    if (spec.at("type") == "array") {
      record[key] = "x";
    }
    add(key + " of a wrong type", record);
    if (spec.contains("fields")) {
      record = good;
      if (!record[key].is_object()) record[key] = json::object();
      record[key]["no_such_field"] = 1;
      add(key + " with an unknown field", record);
    }
  }
  const auto with = [&](const std::string& name, const std::string& key, const json& value) {
    json record = good;
    record[key] = value;
    add(name, record);
  };
  with("label not in the descriptor", "label", "EIT*");
  with("planner not the label's", "planner", "bitstar");
  with("trial out of range", "trial", 99);
  with("trial negative", "trial", -1);
  with("trial huge", "trial", 18446744073709551615ULL);
  with("trial a string", "trial", "1");
  with("trial a fraction", "trial", 1.5);
  with("seed beyond 32 bits", "seed", 4294967296LL);
  with("time limit not the experiment's", "time_limit", 9.0);
  // A trial's place and seed follow from the experiment, its label and its index.
  with("seed not the trial's", "seed", good.at("seed").get<std::uint32_t>() + 1);
  with("seed of another trial", "seed", runner::trialPlace(experiment, 1, 0).seed);
  with("ordinal not the trial's", "ordinal", good.at("ordinal").get<long>() + 1);
  with("status unknown", "status", "done");
  with("an unknown field", "colour", "blue");
  with("a negative wall time", "wall_time", -0.5);
  json record = good;
  record["improvements"] = json::array({{{"time", 0.1}}});
  add("improvement without a cost", record);
  record = good;
  record["improvements"] = json::array({{{"time", -1.0}, {"cost", 3.0}}});
  add("improvement at a negative time", record);
  record = good;
  record["counters"]["steering_calls"] = 2.5;
  add("a fractional counter", record);
  record = good;
  record["parameters"]["samples_per_batch"] = 100;
  add("a parameter that is not text", record);
  all.push_back({"a trial twice", first + first});
  record = good;
  record["world"] = {{"family", "doors"}, {"parameter", 0.8}, {"seed", 3}};
  add("a world in an experiment of one world", record);
  all.push_back({"not an object", first + "[1, 2]\n"});
  all.push_back({"a record with only a label and a trial",
                 first + R"({"label": "BIT*", "trial": 1})" + "\n"});
  return all;
}

// The message analysis/trial_records.py gives for each directory, one Python process for all
// (summarize.py itself, which prints the same message, is run on the first: importing scipy
// for each case would take most of a minute).
std::vector<std::string> pythonMessages(const std::vector<std::string>& directories) {
  const ScratchDirectory scratch;
  std::string list;
  for (const auto& directory : directories) list += directory + "\n";
  writeText(scratch / "directories", list);
  writeText(scratch / "check.py",
            "import json, sys\n"
            "sys.path.insert(0, sys.argv[1])\n"
            "import trial_records\n"
            "for directory in open(sys.argv[2]).read().split():\n"
            "    try:\n"
            "        trial_records.read_trials(directory)\n"
            "        print(json.dumps('accepted'))\n"
            "    except trial_records.TrialsError as error:\n"
            "        print(json.dumps(str(error)))\n");
  const Shell run =
      shell("/usr/bin/python3 '" + (scratch / "check.py") + "' '" + std::string(BTIT_SOURCE_DIR) +
            "/analysis' '" + (scratch / "directories") + "'");
  EXPECT_EQ(run.status, 0) << run.err;
  std::vector<std::string> messages;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    messages.push_back(json::parse(line).get<std::string>());
  }
  return messages;
}

TEST(RecordConformance, BtitAndTheAnalysisToolsRefuseEachBadRecordWithOneMessage) {
  const runner::Experiment experiment = runner::resolveDescriptor(dataFile("tiny.json"));
  const std::vector<BadRecords> all = cases(experiment);
  const ScratchDirectory scratch;
  std::vector<std::string> directories;
  std::vector<std::string> btitMessages;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::string directory = scratch / std::to_string(k);
    std::filesystem::create_directories(directory);
    writeText(directory + "/descriptor.json", experiment.resolved.dump(2));
    writeText(directory + "/trials.jsonl", all[k].lines);
    const Shell exported =
        shell(btit("export-ompl '" + directory + "' -o '" + directory + "/x.log'"));
    EXPECT_EQ(exported.status, 2) << all[k].name << ": " << exported.err;
    EXPECT_EQ(exported.err.find("internal error"), std::string::npos) << exported.err;
    EXPECT_NE(exported.err.find(directory + "/trials.jsonl:2"), std::string::npos)
        << all[k].name << ": " << exported.err;
    directories.push_back(directory);
    btitMessages.push_back(message(exported.err, "btit export-ompl: error: "));
  }
  const std::vector<std::string> python = pythonMessages(directories);
  ASSERT_EQ(python.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(btitMessages[k], python[k]) << all[k].name;
  }
  // The tool itself: exit status 2, the same message after its name, no traceback.
  const Shell summarized = shell("/usr/bin/python3 '" + std::string(BTIT_SOURCE_DIR) +
                                 "/analysis/summarize.py' '" + directories.front() + "'");
  EXPECT_EQ(summarized.status, 2) << summarized.err;
  EXPECT_EQ(summarized.err.find("Traceback"), std::string::npos) << summarized.err;
  EXPECT_EQ(message(summarized.err, "summarize: "), btitMessages.front());
  // Every schema field gave at least one case: a schema read as empty would compare nothing.
  EXPECT_GE(all.size(), 50u);
}

}  // namespace
}  // namespace btit::testing
