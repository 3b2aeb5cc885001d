// `btit list`: the registered components of each kind, read from their registries (as text, as
// the Markdown tables the documentation embeds, or as JSON for scripts/sync-components.py).
#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/SystemJson.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/planners/GraphStrategies.h"
#include "common/Error.h"
#include "common/Text.h"
#include "dynamics/LtiSystem.h"
#include "experiments/cli/Commands.h"

namespace btit::cli {

namespace {

constexpr const char* kUsage =
    "usage: btit list [KIND...] [--markdown | --json]\n"
    "  Lists the registered components of each KIND (default: all of them): planners,\n"
    "  termination (BTIT*'s termination policies), sampling and connection (the sampling and\n"
    "  connection strategies of BTIT*'s graph), systems (the built-in models; any other system\n"
    "  goes in the problem file), each with a one-line description; BTIT*'s default is marked.\n"
    "  --markdown prints the tables the documentation embeds (checked by the test\n"
    "  repository.components); --json prints the registries of the KINDs (default: all) with\n"
    "  each planner's declared parameters (defaults and ranges), for scripts/sync-components.py,\n"
    "  and each system's object and default state bounds (dynamics/builtin_systems.json).\n";

// A table of one kind of component: a heading, column names, the column that describes an
// entry, and one row of cells per entry.
struct Table {
  std::string kind;
  std::string heading;
  std::vector<std::string> columns;
  std::size_t described = 1;
  std::vector<std::vector<std::string>> rows;
};

std::string code(const std::string& text) {
  return "`" + text + "`";
}

// BTIT*'s default value of a parameter (the paper's choice of the component).
std::string btitDefault(const std::string& parameter) {
  for (const auto& param : algorithms::declaredParameters("btitstar")) {
    if (param.name == parameter) return param.value;
  }
  return "";
}

std::string mark(const std::string& name, const std::string& defaultName, bool markdown) {
  const std::string shown = markdown ? code(name) : name;
  return name == defaultName ? shown + " (default)" : shown;
}

std::string settings(const std::map<std::string, std::string>& values, bool markdown) {
  std::vector<std::string> parts;
  for (const auto& [key, value] : values) {
    parts.push_back(markdown ? code(key + "=" + value) : key + "=" + value);
  }
  return parts.empty() ? "-" : joined(parts);
}

Table planners(bool markdown) {
  Table table{"planners",
              "planners (`--planner`, descriptors' `planner`)",
              {"planner", "what it is", "edge heuristic", "btit's defaults", "kept fixed"},
              1,
              {}};
  for (const auto& entry : algorithms::plannerEntries()) {
    table.rows.push_back({markdown ? code(entry.name) : entry.name, entry.summary,
                          algorithms::kinodynamic::toString(entry.heuristic),
                          settings(entry.defaults, markdown), settings(entry.required, markdown)});
  }
  return table;
}

Table termination(bool markdown) {
  Table table{"termination",
              "termination policies (BTIT*'s `termination`)",
              {"policy", "sound", "stops"},
              2,
              {}};
  const std::string chosen = btitDefault("termination");
  for (const auto& entry : btitstar::terminationPolicies().entries()) {
    table.rows.push_back({mark(entry.name, chosen, markdown),
                          entry.create()->isSound() ? "yes" : "no", entry.summary});
  }
  return table;
}

template <typename Registry>
Table strategies(const std::string& kind, const std::string& parameter, const Registry& registry,
                 bool markdown) {
  Table table{
      kind, kind + " strategies (BTIT*'s `" + parameter + "`)", {kind, "what it does"}, 1, {}};
  const std::string chosen = btitDefault(parameter);
  for (const auto& entry : registry.entries()) {
    table.rows.push_back({mark(entry.name, chosen, markdown), entry.summary});
  }
  return table;
}

Table systems(bool markdown) {
  Table table{"systems",
              "systems by name (a problem's `system`; any other system is a system object)",
              {"system", "what it is", "states", "inputs", "position"},
              1,
              {}};
  for (const auto& entry : dynamics::systems().entries()) {
    const dynamics::LtiSystem system = entry.create();
    table.rows.push_back({markdown ? code(entry.name) : entry.name, entry.summary,
                          std::to_string(system.stateDimension()),
                          std::to_string(system.inputDimension()),
                          std::to_string(system.positionDimension)});
  }
  return table;
}

const std::vector<std::string>& kinds() {
  static const std::vector<std::string> names = {"planners", "termination", "sampling",
                                                 "connection", "systems"};
  return names;
}

Table tableOf(const std::string& kind, bool markdown) {
  if (kind == "planners") return planners(markdown);
  if (kind == "termination") return termination(markdown);
  if (kind == "sampling") {
    return strategies("sampling", "sampling", planners::samplingStrategies(), markdown);
  }
  if (kind == "systems") return systems(markdown);
  return strategies("connection", "connection", planners::connectionStrategies(), markdown);
}

// name, description, then the other columns as "column: value" (those that say something).
void printText(const Table& table) {
  std::cout << table.heading << ":\n";
  std::size_t width = 0;
  for (const auto& row : table.rows) width = std::max(width, row[0].size());
  const std::size_t described = table.described;
  for (const auto& row : table.rows) {
    std::cout << "  " << row[0] << std::string(width + 2 - row[0].size(), ' ') << row[described];
    std::vector<std::string> more;
    for (std::size_t column = 1; column < row.size(); ++column) {
      if (column != described && row[column] != "-") {
        more.push_back(table.columns[column] + ": " + row[column]);
      }
    }
    if (!more.empty()) std::cout << " (" << joined(more, "; ") << ")";
    std::cout << "\n";
  }
}

void printMarkdown(const Table& table) {
  std::cout << "| " << joined(table.columns, " | ") << " |\n|";
  for (std::size_t column = 0; column < table.columns.size(); ++column) std::cout << "---|";
  std::cout << "\n";
  for (const auto& row : table.rows) std::cout << "| " << joined(row, " | ") << " |\n";
}

nlohmann::json json(const std::vector<std::string>& chosen) {
  const auto wanted = [&](const char* kind) {
    return chosen.empty() || std::find(chosen.begin(), chosen.end(), kind) != chosen.end();
  };
  nlohmann::json out;
  if (wanted("planners")) {
    for (const auto& entry : algorithms::plannerEntries()) {
      nlohmann::json parameters = nlohmann::json::object();
      for (const auto& param : algorithms::declaredParameters(entry.name)) {
        parameters[param.name] = {{"default", param.value}, {"range", param.range}};
      }
      out["planners"].push_back({{"name", entry.name},
                                 {"summary", entry.summary},
                                 {"heuristic", algorithms::kinodynamic::toString(entry.heuristic)},
                                 {"defaults", entry.defaults},
                                 {"required", entry.required},
                                 {"parameters", parameters}});
    }
  }
  if (wanted("termination")) {
    for (const auto& entry : btitstar::terminationPolicies().entries()) {
      out["termination"].push_back(
          {{"name", entry.name}, {"summary", entry.summary}, {"sound", entry.create()->isSound()}});
    }
  }
  if (wanted("sampling")) {
    for (const auto& entry : planners::samplingStrategies().entries()) {
      out["sampling"].push_back({{"name", entry.name}, {"summary", entry.summary}});
    }
  }
  if (wanted("connection")) {
    for (const auto& entry : planners::connectionStrategies().entries()) {
      out["connection"].push_back({{"name", entry.name}, {"summary", entry.summary}});
    }
  }
  if (wanted("systems")) {
    // Each model's system object and default bounds: what the Python tools read from
    // dynamics/builtin_systems.json (a test keeps that file equal to `btit list systems --json`).
    const auto values = [](const Eigen::VectorXd& v) {
      return std::vector<double>(v.data(), v.data() + v.size());
    };
    for (const auto& entry : dynamics::systems().entries()) {
      const dynamics::LtiSystem system = entry.create();
      out["systems"].push_back(
          {{"name", entry.name},
           {"summary", entry.summary},
           {"system", algorithms::systemToJson(system)},
           {"state_bounds", {{"lower", values(system.lower)}, {"upper", values(system.upper)}}}});
    }
  }
  return out;
}

}  // namespace

int runList(const Args& args) {
  bool markdown = false, asJson = false;
  std::vector<std::string> chosen;
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--markdown") {
      markdown = true;
    } else if (arg == "--json") {
      asJson = true;
    } else if (std::find(kinds().begin(), kinds().end(), arg) != kinds().end()) {
      chosen.push_back(arg);
    } else {
      throw InputError(describeInput(
          arg, "", "not a kind of component (known: " + joined(kinds()) + ") nor an option"));
    }
  }
  if (markdown && asJson) {
    throw InputError(describeInput("--json", "", "cannot be combined with --markdown"));
  }
  if (asJson) {
    std::cout << json(chosen).dump(1) << "\n";
    return 0;
  }
  if (chosen.empty()) chosen = kinds();
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const Table table = tableOf(chosen[i], markdown);
    if (i > 0) std::cout << "\n";
    if (markdown && chosen.size() > 1) std::cout << table.heading << ":\n\n";
    if (markdown) {
      printMarkdown(table);
    } else {
      printText(table);
    }
  }
  return 0;
}

}  // namespace btit::cli
