#include "experiments/bench/EdgeRecords.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/Error.h"

namespace btit::bench {

namespace {

using nlohmann::json;

[[noreturn]] void malformed(const std::string& path, const std::string& field,
                            const std::string& why) {
  throw InputError(describeInput(path, field, why));
}

}  // namespace

double recordedValue(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return std::strtod(text, nullptr);
}

EdgeRecords loadEdgeRecords(const std::string& path) {
  std::ifstream file(path);
  if (!file) malformed(path, "", "cannot read the file");
  json data;
  try {
    data = json::parse(file);
  } catch (const json::exception& e) {
    malformed(path, "", std::string("malformed JSON: ") + e.what());
  }
  EdgeRecords records;
  try {
    records.problem = data.at("problem").get<std::string>();
    records.run = data.at("run").get<std::string>();
    records.statesPerEdge = data.at("states_per_edge").get<int>();
    records.stateDimension = data.at("state_dimension").get<int>();
    records.edgesInRun = data.at("edges_in_run").get<std::size_t>();
  } catch (const json::exception& e) {
    malformed(path, "",
              std::string("a header field is missing or has the wrong type: ") + e.what());
  }
  if (records.statesPerEdge < 1) malformed(path, "states_per_edge", "must be >= 1");
  if (records.stateDimension < 1) malformed(path, "state_dimension", "must be >= 1");
  if (!data.contains("edges")) malformed(path, "edges", "missing");
  const json& edges = data["edges"];
  if (!edges.is_array() || edges.empty()) malformed(path, "edges", "must be a non-empty array");
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::string field = "edges[" + std::to_string(e) + "]";
    const json& edge = edges[e];
    if (!edge.is_array() || edge.size() != 2 * records.stateDimension + 1u) {
      malformed(path, field,
                "must hold x0, x1 and the first invalid rank (" +
                    std::to_string(2 * records.stateDimension + 1) + " numbers)");
    }
    for (std::size_t i = 0; i + 1 < edge.size(); ++i) {
      if (!edge[i].is_number()) malformed(path, field, "a state value is not a number");
      records.states.push_back(edge[i].get<double>());
    }
    if (!edge.back().is_number_integer() || edge.back().get<int>() < 0 ||
        edge.back().get<int>() > records.statesPerEdge) {
      malformed(path, field, "the first invalid rank must be an integer in [0, states_per_edge]");
    }
    records.firstInvalid.push_back(edge.back().get<int>());
  }
  return records;
}

void saveEdgeRecords(const EdgeRecords& records, const std::string& path) {
  json edges = json::array();
  for (std::size_t e = 0; e < records.size(); ++e) {
    json edge = json::array();
    for (int i = 0; i < 2 * records.stateDimension; ++i) {
      edge.push_back(records.states[2 * e * records.stateDimension + i]);
    }
    edge.push_back(records.firstInvalid[e]);
    edges.push_back(std::move(edge));
  }
  const json data = {{"problem", records.problem},
                     {"run", records.run},
                     {"states_per_edge", records.statesPerEdge},
                     {"state_dimension", records.stateDimension},
                     {"edges_in_run", records.edgesInRun},
                     {"edges", edges}};
  std::ofstream file(path);
  // One edge per line: the file stays diffable.
  file << "{\n";
  bool first = true;
  for (const auto& [key, value] : data.items()) {
    if (key == "edges") continue;
    file << (first ? "" : ",\n") << " " << json(key).dump() << ": " << value.dump();
    first = false;
  }
  file << ",\n \"edges\": [\n";
  for (std::size_t e = 0; e < edges.size(); ++e) {
    file << "  " << edges[e].dump() << (e + 1 < edges.size() ? ",\n" : "\n");
  }
  file << " ]\n}\n";
  if (!file) throw InputError(describeInput(path, "", "cannot write the file"));
}

}  // namespace btit::bench
