#include "experiments/runner/TrialRecord.h"

#include <algorithm>
#include <map>

#include "common/Error.h"
#include "common/Files.h"
#include "common/JsonFile.h"
#include "common/Text.h"
#include "experiments/runner/Seeds.h"

namespace btit::runner {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// The schema in the file's order: the order in which fields are checked, so that the first
// complaint is the same here and in analysis/trial_records.py.
const ordered_json& recordSchema() {
  static const ordered_json schema = ordered_json::parse(trialRecordSchemaText()).at("record");
  return schema;
}

std::string join(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

// "an integer or null": the types a schema entry admits, for messages.
std::string typeText(const ordered_json& types) {
  static const std::map<std::string, std::string> names = {
      {"integer", "an integer"},    {"number", "a number"}, {"string", "a string"},
      {"boolean", "true or false"}, {"null", "null"},       {"object", "an object"},
      {"array", "an array"}};
  std::string text;
  for (const auto& type : types) {
    text += (text.empty() ? "" : " or ") + names.at(type.get<std::string>());
  }
  return text;
}

bool hasType(const json& value, const std::string& type) {
  if (type == "integer") return value.is_number_integer();
  if (type == "number") return value.is_number();
  if (type == "string") return value.is_string();
  if (type == "boolean") return value.is_boolean();
  if (type == "null") return value.is_null();
  if (type == "object") return value.is_object();
  return type == "array" && value.is_array();
}

// A number as the messages show it: integers exactly, others as JSON writes them.
std::string numberText(const ordered_json& bound) {
  return bound.dump();
}

class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& complaint) const {
    throw InputError(describeInput(source_, field, complaint));
  }

  void value(const ordered_json& spec, const json& value, const std::string& field) const {
    const ordered_json types =
        spec.at("type").is_array() ? spec.at("type") : ordered_json::array({spec.at("type")});
    const bool typed = std::any_of(types.begin(), types.end(), [&](const ordered_json& type) {
      return hasType(value, type.get<std::string>());
    });
    if (!typed) {
      fail(field, "must be " + typeText(types) + ", got " + shown(value));
    }
    if (value.is_number()) {
      if (spec.contains("minimum") && value.get<double>() < spec.at("minimum").get<double>()) {
        fail(field, "must be at least " + numberText(spec.at("minimum")) + ", got " + shown(value));
      }
      if (spec.contains("maximum") && value.get<double>() > spec.at("maximum").get<double>()) {
        fail(field, "must be at most " + numberText(spec.at("maximum")) + ", got " + shown(value));
      }
    }
    if (spec.contains("enum") && value.is_string()) {
      const auto& allowed = spec.at("enum");
      if (std::find(allowed.begin(), allowed.end(), value.get<std::string>()) == allowed.end()) {
        std::vector<std::string> names;
        for (const auto& name : allowed) names.push_back(name.get<std::string>());
        fail(field, "must be one of " + joined(names) + ", got " + shown(value));
      }
    }
    if (value.is_object() && spec.contains("fields")) {
      object(spec.at("fields"), value, field);
    }
    if (value.is_object() && spec.contains("values")) {
      for (const auto& [key, entry] : value.items()) {
        this->value(spec.at("values"), entry, join(field, key));
      }
    }
    if (value.is_array() && spec.contains("items")) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        this->value(spec.at("items"), value[i], field + "[" + std::to_string(i) + "]");
      }
    }
  }

  // Every listed field present (unless optional) and admitted, in the schema's order; then no
  // key the schema does not list, in sorted order.
  void object(const ordered_json& fields, const json& object, const std::string& field) const {
    for (const auto& [key, spec] : fields.items()) {
      const auto found = object.find(key);
      if (found == object.end()) {
        if (spec.value("required", true)) {
          fail(join(field, key), "required field is missing");
        }
        continue;
      }
      value(spec, *found, join(field, key));
    }
    for (const auto& [key, entry] : object.items()) {
      if (!fields.contains(key)) {
        std::vector<std::string> known;
        for (const auto& [name, spec] : fields.items()) known.push_back(name);
        fail(join(field, key), "unknown field (known: " + joined(known) + ")");
      }
    }
  }

 private:
  const std::string& source_;
};

}  // namespace

TrialPlace trialPlace(const Experiment& experiment, std::size_t config, long trial) {
  return {trial * static_cast<long>(experiment.configs.size()) + static_cast<long>(config),
          deriveSeed(experiment.seed, experiment.configs[config].label, trial)};
}

TrialKey checkTrialRecord(const json& record, const Experiment& experiment,
                          const std::string& source) {
  const Checker check(source);
  if (!record.is_object()) {
    check.fail("", "a trial record must be a JSON object, got " + shown(record));
  }
  check.object(recordSchema(), record, "");
  // The record belongs to this experiment: one of its configurations, one of its trials, in
  // that trial's place, with that trial's seed and budget.
  const std::string label = record.at("label").get<std::string>();
  const auto config = std::find_if(experiment.configs.begin(), experiment.configs.end(),
                                   [&](const PlannerConfig& c) { return c.label == label; });
  if (config == experiment.configs.end()) {
    std::vector<std::string> labels;
    for (const auto& c : experiment.configs) labels.push_back(c.label);
    check.fail("label", shown(record.at("label")) +
                            " is not a configuration of the experiment (labels: " + joined(labels) +
                            ")");
  }
  if (record.at("planner").get<std::string>() != config->planner) {
    check.fail("planner", "configuration " + shown(record.at("label")) + " runs \"" +
                              config->planner + "\", got " + shown(record.at("planner")));
  }
  // Compared as doubles first: an integer beyond a long must not wrap into range.
  const long trials = experiment.trialsPerConfiguration();
  if (record.at("trial").get<double>() >= static_cast<double>(trials)) {
    check.fail("trial", "the experiment has trials 0 to " + std::to_string(trials - 1) + ", got " +
                            shown(record.at("trial")));
  }
  const long trial = record.at("trial").get<long>();
  // A trial of a family sweep plans on the world its index names (Experiment::unitOf).
  const FamilyUnit* unit = experiment.unitOf(trial);
  if (unit == nullptr && record.contains("world")) {
    check.fail("world", "the experiment plans on one world, not a family's, got " +
                            shown(record.at("world")));
  }
  if (unit != nullptr) {
    const json expected = worldRecord(experiment.family->family, *unit);
    if (!record.contains("world")) {
      check.fail("world", "trial " + std::to_string(trial) + " of a family sweep is on world " +
                              expected.dump() + ": the record must say so");
    }
    if (record.at("world") != expected) {
      check.fail("world", "trial " + std::to_string(trial) + " is on world " + expected.dump() +
                              ", got " + shown(record.at("world")));
    }
  }
  // The trial's place and seed are functions of the experiment, its label and its index: a
  // record that disagrees was run as another trial (or in another experiment) and would stand
  // in for a trial that was never run with this one's seed.
  const TrialPlace place =
      trialPlace(experiment, static_cast<std::size_t>(config - experiment.configs.begin()), trial);
  if (record.at("ordinal").get<double>() != static_cast<double>(place.ordinal)) {
    check.fail("ordinal", trialText({label, trial}) + " runs at ordinal " +
                              std::to_string(place.ordinal) + ", got " +
                              shown(record.at("ordinal")));
  }
  if (record.at("seed").get<double>() != static_cast<double>(place.seed)) {
    check.fail("seed", trialText({label, trial}) + " runs with seed " + std::to_string(place.seed) +
                           ", got " + shown(record.at("seed")));
  }
  if (record.at("time_limit").get<double>() != experiment.time) {
    check.fail("time_limit", "the experiment's time per trial is " + shown(json(experiment.time)) +
                                 ", got " + shown(record.at("time_limit")));
  }
  return {label, trial};
}

std::string trialText(const TrialKey& key) {
  return "trial " + std::to_string(key.trial) + " of '" + key.label + "'";
}

TrialsScan scanTrials(const std::string& path, const Experiment& experiment,
                      const std::function<void(json&&, const TrialKey&)>& each) {
  TrialsScan scan;
  struct stat status {};
  if (::lstat(path.c_str(), &status) != 0 && errno == ENOENT) {
    return scan;
  }
  InputFile file(path, "cannot read the trial records");
  std::map<TrialKey, long> lines;
  std::string buffer;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = buffer.find('\n', begin);
    if (end == std::string::npos) {
      buffer.erase(0, begin);
      begin = 0;
      if (buffer.size() > kMaxRecordBytes) {
        file.fail("line " + std::to_string(scan.lines + 1) + " is longer than " +
                  std::to_string(kMaxRecordBytes) + " bytes, the longest record btit reads");
      }
      if (file.read(buffer, 1 << 16) == 0) {
        break;
      }
      continue;
    }
    ++scan.lines;
    const std::string source = path + ":" + std::to_string(scan.lines);
    const std::string line = buffer.substr(begin, end - begin);
    scan.wholeBytes += line.size() + 1;
    begin = end + 1;
    if (line.empty()) {
      throw InputError(describeInput(source, "", "malformed record: an empty line"));
    }
    json record = parseJsonText(line, source, "malformed record");
    const TrialKey key = checkTrialRecord(record, experiment, source);
    const auto [where, inserted] = lines.emplace(key, scan.lines);
    if (!inserted) {
      throw InputError(describeInput(source, "",
                                     trialText(key) + " is recorded twice (also at line " +
                                         std::to_string(where->second) + ")"));
    }
    each(std::move(record), key);
  }
  scan.torn = buffer;
  return scan;
}

std::vector<json> readTrials(const std::string& path, const Experiment& experiment) {
  std::vector<json> records;
  scanTrials(path, experiment,
             [&](json&& record, const TrialKey&) { records.push_back(std::move(record)); });
  return records;
}

}  // namespace btit::runner
