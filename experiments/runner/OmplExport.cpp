#include "experiments/runner/OmplExport.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "experiments/runner/Descriptor.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

using nlohmann::json;

namespace {

// OMPL's PlannerStatus names, in its order, so that Planner Arena shows the usual statuses.
const char* const kStatusEnum =
    "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
    "Approximate solution|Exact solution|Crash|Abort|Infeasible";

int statusIndex(const std::string& status) {
  if (status == "solved") {
    return 6;
  }
  if (status == "unsolved") {
    return 4;
  }
  if (status == "crashed") {
    return 7;
  }
  if (status == "overran") {
    return 8;
  }
  return 0;
}

std::string number(double value) {
  if (!std::isfinite(value)) {
    return "inf";
  }
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

// A record's number, or empty (NULL in the database) when it has none.
std::string field(const json& value) {
  if (value.is_number_integer()) {
    return std::to_string(value.get<long long>());
  }
  if (value.is_number()) {
    return number(value.get<double>());
  }
  if (value.is_boolean()) {
    return value.get<bool>() ? "1" : "0";
  }
  return "";
}

const json& at(const json& record, const char* key, const char* inner = nullptr) {
  static const json null;
  if (!record.is_object() || !record.contains(key)) {
    return null;
  }
  if (inner == nullptr) {
    return record.at(key);
  }
  const json& outer = record.at(key);
  return outer.is_object() && outer.contains(inner) ? outer.at(inner) : null;
}

// One run property: its OMPL type and how to read it from a trial record.
struct Property {
  const char* name;
  const char* type;
  std::function<std::string(const json&)> read;
};

std::vector<Property> runProperties() {
  const auto plain = [](const char* key, const char* inner = nullptr) {
    return [key, inner](const json& record) { return field(at(record, key, inner)); };
  };
  return {
      {"time", "REAL", plain("planning_time")},
      {"solved", "BOOLEAN",
       [](const json& record) {
         return std::string(record.value("status", "") == "solved" ? "1" : "0");
       }},
      {"status", "ENUM",
       [](const json& record) { return std::to_string(statusIndex(record.value("status", ""))); }},
      {"best cost", "REAL", plain("final_cost")},
      {"first solution time", "REAL", plain("first_solution", "time")},
      {"first solution cost", "REAL", plain("first_solution", "cost")},
      {"improvements", "INTEGER",
       [](const json& record) {
         return std::to_string(record.value("improvements", json::array()).size());
       }},
      {"wall time", "REAL", plain("wall_time")},
      {"setup time", "REAL", plain("setup_time")},
      {"memory", "REAL",
       [](const json& record) {
         const json& kib = at(record, "peak_memory_kib");
         return kib.is_number() ? number(kib.get<double>() / 1024.0) : std::string();
       }},
      {"seed", "INTEGER", plain("seed")},
      {"trial", "INTEGER", plain("trial")},
      {"steering calls", "INTEGER", plain("counters", "steering_calls")},
      {"steering solves", "INTEGER", plain("counters", "steering_solves")},
      {"motion checks", "INTEGER", plain("counters", "motion_checks")},
      {"state checks", "INTEGER", plain("counters", "state_checks")},
  };
}

// OMPL reads the experiment name as the last word of its line.
std::string oneWord(std::string text) {
  for (char& c : text) {
    if (c == ' ' || c == '\t' || c == '\n') {
      c = '_';
    }
  }
  return text.empty() ? "btit" : text;
}

}  // namespace

std::vector<std::pair<double, double>> costGrid(const json& improvements, double limit,
                                                double resolution) {
  std::vector<std::pair<double, double>> grid;
  const long steps = static_cast<long>(std::floor(limit / resolution + 1e-9));
  std::size_t next = 0;
  double best = std::numeric_limits<double>::infinity();
  for (long k = 1; k <= steps; ++k) {
    // Rounded to a nanosecond so that grid times print short and stay distinct.
    const double t = std::round(static_cast<double>(k) * resolution * 1e9) / 1e9;
    while (next < improvements.size() && improvements[next].value("time", 0.0) <= t) {
      const json& cost = improvements[next].at("cost");
      if (cost.is_number()) {
        best = std::min(best, cost.get<double>());
      }
      ++next;
    }
    grid.emplace_back(t, best);
  }
  return grid;
}

namespace {

// The machine and the date the results were made on (version.json), else this one and now.
std::pair<std::string, std::string> hostAndDate(const std::string& directory) {
  std::string host = hostName();
  std::string date = utcNow();
  const json version = readVersion(directory);
  if (version.is_object()) {
    if (version.contains("host") && version.at("host").is_string()) {
      host = version.at("host").get<std::string>();
    }
    if (version.contains("created") && version.at("created").is_string()) {
      date = version.at("created").get<std::string>();
    }
  }
  return {host, date};
}

// The log's header: the experiment, its properties and budget, and the status enum.
void writeExperimentHeader(const json& descriptor, const Experiment& experiment,
                           const std::string& directory, double totalTime, std::ostream& log) {
  const auto [host, date] = hostAndDate(directory);
  log << "btit version " << BTIT_VERSION << "\n";
  log << "Experiment " << oneWord(experiment.name) << "\n";
  log << "3 experiment properties\n";
  log << "cost_resolution REAL = " << number(experiment.costResolution) << "\n";
  log << "trials INTEGER = " << experiment.trials << "\n";
  log << "problem_source VARCHAR(1024) = " << descriptor.value("problem_source", "") << "\n";
  log << "Running on " << oneWord(host) << "\n";
  log << "Starting at " << date << "\n";
  log << "<<<|\n" << descriptor.dump(1) << "\n|>>>\n";
  log << experiment.seed << " is the random seed\n";
  log << number(experiment.time) << " seconds per run\n";
  log << "0 MB per run\n";
  log << experiment.trialsPerConfiguration() << " runs per planner\n";
  log << number(totalTime) << " seconds spent to collect the data\n";
  log << "1 enum type\n" << kStatusEnum << "\n";
}

// One planner's block: its common properties (parameters as its runs recorded them, adapter),
// one line of run properties per run, and each run's cost on the grid of the experiment.
void writePlannerBlock(const PlannerConfig& config, const std::vector<const json*>& runs,
                       const Experiment& experiment, const std::vector<Property>& properties,
                       std::ostream& log) {
  log << config.label << "\n";
  json parameters = json::object();
  json adapter = adapterToJson(config.adapter, true);
  for (const json* record : runs) {
    if (at(*record, "parameters").is_object()) {
      parameters = record->at("parameters");
      break;
    }
  }
  log << parameters.size() + adapter.size() + 1 << " common properties\n";
  log << "planner = " << config.planner << "\n";
  for (const auto& [name, value] : parameters.items()) {
    log << name << " = " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
  }
  for (const auto& [name, value] : adapter.items()) {
    log << "adapter." << name << " = "
        << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
  }
  log << properties.size() << " properties for each run\n";
  for (const auto& property : properties) {
    log << property.name << " " << property.type << "\n";
  }
  log << runs.size() << " runs\n";
  for (const json* record : runs) {
    for (const auto& property : properties) {
      log << property.read(*record) << "; ";
    }
    log << "\n";
  }
  log << "2 progress properties for each run\n";
  log << "time REAL\nbest cost REAL\n";
  log << runs.size() << " runs\n";
  for (const json* record : runs) {
    const json improvements = record->value("improvements", json::array());
    for (const auto& [t, cost] :
         costGrid(improvements, experiment.time, experiment.costResolution)) {
      log << number(t) << "," << number(cost) << ",;";
    }
    log << "\n";
  }
  log << ".\n";
}

}  // namespace

void exportOmplLog(const std::string& directory, std::ostream& log, std::ostream& notes) {
  // No run appends while the log is made (a second writer waits for none: it is refused).
  const DirectoryLock lock(directory, "btit export-ompl", true);
  const json descriptor = readDescriptor(directory);
  const Experiment experiment = readExperiment(directory);
  const std::string trialsPath = directory + "/trials.jsonl";
  std::vector<json> records;
  const TrialsScan scan = scanTrials(trialsPath, experiment, [&](json&& record, const TrialKey&) {
    records.push_back(std::move(record));
  });
  if (!scan.torn.empty()) {
    notes << trialsPath << ": its last line (" << scan.torn.size()
          << " bytes) is not a whole record, left out\n";
  }
  std::map<std::string, std::vector<const json*>> byLabel;
  double totalTime = 0.0;
  for (const auto& record : records) {
    byLabel[record.value("label", "")].push_back(&record);
    totalTime += record.value("wall_time", 0.0);
  }
  writeExperimentHeader(descriptor, experiment, directory, totalTime, log);
  const auto properties = runProperties();
  log << experiment.configs.size() << " planners\n";
  for (const auto& config : experiment.configs) {
    writePlannerBlock(config, byLabel[config.label], experiment, properties, log);
  }
}

}  // namespace btit::runner
