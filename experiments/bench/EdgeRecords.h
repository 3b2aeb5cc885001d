// Edges recorded from real planning runs (experiments/bench/data/*.edges.json), for the
// whole-edge check benchmarks of bench_collision: written by bench_record_edges, read by both.
#pragma once

#include <string>
#include <vector>

namespace btit::bench {

/// The recorded edges of one run: each edge's states and its answer one state at a time.
struct EdgeRecords {
  /// Problem descriptor of the run, repository-relative.
  std::string problem;
  /// The run: planner, seed and the parameters set (as given to the recorder).
  std::string run;
  /// States checked per edge (N).
  int statesPerEdge = 200;
  /// Values per state.
  int stateDimension = 0;
  /// Distinct directed edges whose check the run started (the records are a subset).
  std::size_t edgesInRun = 0;
  /// x0 then x1 of each recorded edge (2 stateDimension values per edge).
  std::vector<double> states;
  /// Per edge: the rank of its first invalid state in bisection order, N when it is valid.
  std::vector<int> firstInvalid;

  /// Number of recorded edges.
  std::size_t size() const { return firstInvalid.size(); }
  /// x0 of edge e.
  const double* from(std::size_t e) const { return &states[2 * e * stateDimension]; }
  /// x1 of edge e.
  const double* to(std::size_t e) const { return &states[(2 * e + 1) * stateDimension]; }
};

/// Reads a record file; throws InputError naming the file and the field when it is malformed.
EdgeRecords loadEdgeRecords(const std::string& path);
/// Writes records to path (JSON; states with 10 significant digits, which the records hold).
void saveEdgeRecords(const EdgeRecords& records, const std::string& path);
/// value rounded to the 10 significant digits a record file keeps.
double recordedValue(double value);

}  // namespace btit::bench
