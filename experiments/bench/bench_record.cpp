// Records the open lists and successor keys of real BTIT* searches on a lab, for bench_search's
// termination benchmarks (experiments/bench/data/*.open.json). Two batches as the planner runs
// them: a search over the first half of the samples gives C0, then a search over all samples
// looks for improvements (C0 finite, so every policy's check does its real work). The search is
// btitstar::BidirectionalSearch on a LabGraph (the planner's batch graph) with the sound
// meet-safe policy, wrapped to record:
//   - every open vertex's (g, h) per direction when the open lists are at their largest,
//   - (g_y - g_x, h_y - h_x) of every queued successor y of an expanded x, per direction,
//   - the number of queued successors of every expansion.
// Run: build/bin/bench_record --problem environments/worlds/lab_dir.problem.json --samples 2000
//        --seed 1 --out experiments/bench/data/lab_dir.open.json
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "common/Error.h"
#include "experiments/bench/LabGraph.h"

namespace {

using btit::btitstar::Direction;
using btit::btitstar::SearchState;
using btit::btitstar::StopReason;
using btit::btitstar::TerminationPolicy;
using btit::btitstar::VertexId;
using nlohmann::json;

/// Six significant digits: the data file stays small and diffable.
double rounded(double value) {
  if (value == 0.0 || !std::isfinite(value)) return value;
  const double scale = std::pow(10.0, 5 - std::floor(std::log10(std::fabs(value))));
  return std::round(value * scale) / scale;
}

/// meet-safe, recording what the termination benchmarks resample.
class RecordingPolicy : public TerminationPolicy {
 public:
  RecordingPolicy() : inner_(btit::btitstar::makeTerminationPolicy("meet-safe")) {}
  std::string name() const override { return "meet-safe (recorded)"; }
  bool isSound() const override { return inner_->isSound(); }
  void begin(const SearchState& state) override {
    state_ = &state;
    inner_->begin(state);
  }
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const btit::btitstar::SideChoice& choice) override {
    // The open lists at their largest (an O(n) count per check: fine for a recorder).
    std::size_t open = 0;
    for (Direction d : btit::btitstar::kDirections) {
      for (VertexId v = 0; v < state.vertexCount(); ++v) {
        open += state.costToCome(d, v) < btit::btitstar::kInfinity && !state.isClosed(d, v);
      }
    }
    if (open > largestOpen_) {
      largestOpen_ = open;
      snapshot(state);
    }
    return inner_->beforeExpansion(state, choice);
  }
  void onExpansionStart(const SearchState& state, Direction d, VertexId x) override {
    if (expanding_) queuedPerExpansion.push_back(queued_);
    expanding_ = true;
    queued_ = 0;
    inner_->onExpansionStart(state, d, x);
  }
  void onSuccessor(const SearchState& state, Direction d, VertexId x, VertexId y,
                   bool queued) override {
    if (queued) {
      ++queued_;
      arcs[btit::btitstar::index(d)].push_back(
          {rounded(state.costToCome(d, y) - state.costToCome(d, x)),
           rounded(state.heuristic(d, y) - state.heuristic(d, x))});
    }
    inner_->onSuccessor(state, d, x, y, queued);
  }
  /// The open vertices (g finite, not closed) of both sides.
  void snapshot(const SearchState& state) {
    for (Direction d : btit::btitstar::kDirections) {
      json& side = open[btit::btitstar::index(d)];
      side = json::array();
      for (VertexId v = 0; v < state.vertexCount(); ++v) {
        if (state.costToCome(d, v) < btit::btitstar::kInfinity && !state.isClosed(d, v)) {
          side.push_back({rounded(state.costToCome(d, v)), rounded(state.heuristic(d, v))});
        }
      }
    }
    snapshotTaken = true;
  }
  void finish() {
    if (expanding_) queuedPerExpansion.push_back(queued_);
    expanding_ = false;
    if (!snapshotTaken && state_ != nullptr) snapshot(*state_);
  }

  std::array<json, 2> open{json::array(), json::array()};
  std::array<json, 2> arcs{json::array(), json::array()};
  std::vector<int> queuedPerExpansion;
  bool snapshotTaken = false;

 private:
  std::unique_ptr<TerminationPolicy> inner_;
  const SearchState* state_ = nullptr;
  bool expanding_ = false;
  std::size_t largestOpen_ = 0;
  int queued_ = 0;
};

// The options of the command line into options and out (the --out file, empty: stdout).
void parseOptions(int argc, char** argv, btit::bench::LabGraphOptions& options, std::string& out) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw btit::InputError(flag + ": missing value");
    const std::string value = argv[++i];
    const auto count = [&flag, &value] {
      std::size_t used = 0;
      unsigned long parsed = 0;
      try {
        parsed = std::stoul(value, &used);
      } catch (const std::logic_error&) {
        used = 0;
      }
      if (used != value.size() || value.empty() || value[0] == '-') {
        throw btit::InputError(flag + ": expected a non-negative integer, got \"" + value + "\"");
      }
      return parsed;
    };
    if (flag == "--problem") {
      options.problem = value;
    } else if (flag == "--samples") {
      options.samples = static_cast<unsigned int>(count());
    } else if (flag == "--seed") {
      options.seed = static_cast<std::uint32_t>(count());
    } else if (flag == "--out") {
      out = value;
    } else {
      throw btit::InputError("unknown option " + flag);
    }
  }
}

// The record as one JSON line, into out or to stdout.
void writeRecord(const json& record, const std::string& out) {
  if (out.empty()) {
    std::cout << record.dump() << "\n";
  } else {
    std::ofstream file(out);
    file << record.dump() << "\n";
    if (!file) throw btit::InputError("--out: cannot write " + out);
  }
}

int run(int argc, char** argv) {
  btit::bench::LabGraphOptions options;
  options.problem = "environments/worlds/lab_dir.problem.json";
  std::string out;
  parseOptions(argc, argv, options, out);
  // Batch 1 (half the samples, no incumbent) gives C0, batch 2 looks for improvements.
  btit::bench::LabGraphOptions half = options;
  half.samples = options.samples / 2;
  btit::bench::LabGraph first(half);
  btit::btitstar::SearchOptions searchOptions;
  searchOptions.termination = "meet-safe";
  const auto r1 = btit::btitstar::BidirectionalSearch(first, searchOptions).run();
  btit::bench::LabGraph graph(options);
  searchOptions.initialIncumbent = r1.cost;
  auto policy = std::make_unique<RecordingPolicy>();
  RecordingPolicy* recorder = policy.get();
  btit::btitstar::BidirectionalSearch search(graph, searchOptions, std::move(policy));
  const auto r2 = search.run();
  recorder->finish();
  json record = {
      {"problem", options.problem},
      {"samples", options.samples},
      {"seed", options.seed},
      {"policy", "meet-safe"},
      {"radius", graph.radius()},
      {"first_batch",
       {{"samples", half.samples}, {"cost", r1.cost}, {"expansions", r1.totalExpansions()}}},
      {"initial_incumbent", rounded(r1.cost)},
      {"incumbent", rounded(std::isfinite(r2.cost) ? r2.cost : r1.cost)},
      {"stop_reason", btit::btitstar::toString(r2.stopReason)},
      {"expansions", {r2.expansions[0], r2.expansions[1]}},
      {"open", {{"forward", recorder->open[0]}, {"backward", recorder->open[1]}}},
      {"arcs", {{"forward", recorder->arcs[0]}, {"backward", recorder->arcs[1]}}},
      {"queued_per_expansion", recorder->queuedPerExpansion},
  };
  if (!std::isfinite(r1.cost)) {
    throw btit::InputError(options.problem + ": the first batch of " +
                           std::to_string(half.samples) + " samples found no solution");
  }
  writeRecord(record, out);
  std::cerr << options.problem << ": C0 " << r1.cost << ", C " << r2.cost << ", stop "
            << btit::btitstar::toString(r2.stopReason) << ", expansions " << r2.totalExpansions()
            << ", open " << recorder->open[0].size() << " + " << recorder->open[1].size()
            << ", arcs " << recorder->arcs[0].size() << " + " << recorder->arcs[1].size() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const btit::InputError& e) {
    std::cerr << "bench_record: error: " << e.what() << "\n";
    return 2;
  }
}
