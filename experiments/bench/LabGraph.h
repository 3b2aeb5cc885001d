// A batch graph of BTIT* on a real lab, built the way the planner builds its first batch, for the
// search benchmarks and the open-list recorder: n valid samples from the adapter's sampler, the
// PRM* r-disc (or k-nearest) neighbourhood over OMPL's GNAT, directed steering costs and edge
// validity along 200 trajectory states (MotionChecks, as BTITstar::Graph does).
#pragma once

#include <ompl/base/State.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "algorithms/btitstar/SearchGraph.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"

namespace ompl {
template <typename T>
class NearestNeighbors;
}

namespace btit::planners {
class MotionChecks;
}

namespace btit::bench {

/// Absolute path of a repository file (the benchmarks read the labs from the source tree).
std::string sourcePath(const std::string& relative);

/// How a LabGraph is built.
struct LabGraphOptions {
  /// Problem descriptor, repository-relative (e.g. "environments/worlds/lab_dir.problem.json").
  std::string problem;
  /// Samples besides start and goal.
  unsigned int samples = 1000;
  /// Seed of the adapter's samplers.
  std::uint32_t seed = 1;
  /// Neighbours: k-nearest instead of the r-disc.
  bool kNearest = false;
  /// eta of the radius and of k (BTIT*'s default).
  double rewireFactor = 1.001;
  /// States checked per edge (BTIT*'s default, the paper's 200).
  int statesPerEdge = 200;
};

/// The RGG of one batch: vertex 0 is the start, 1 the goal, then the samples. As a SearchGraph
/// it caches neighbour sets, costs and validity like BTITstar::Graph (one search sees each
/// directed edge once); the uncached parts (near*, steer, validate) are what the expansion
/// benchmarks time one by one.
class LabGraph : public btitstar::SearchGraph {
 public:
  /// Builds the adapter for options.problem and draws options.samples valid states.
  explicit LabGraph(const LabGraphOptions& options);
  ~LabGraph() override;
  LabGraph(const LabGraph&) = delete;
  LabGraph& operator=(const LabGraph&) = delete;

  /// Start (Forward) or goal (Backward).
  btitstar::VertexId root(btitstar::Direction d) const override;
  /// Start, goal and samples.
  std::size_t vertexCount() const override { return states_.size(); }
  /// h_F(v) = c*(v, goal), h_B(v) = c*(start, v).
  double heuristic(btitstar::Direction d, btitstar::VertexId v) const override;
  /// The planner's neighbours: cached neighbour set, cached directed costs, sorted by c + h.
  void neighbours(btitstar::Direction d, btitstar::VertexId v,
                  std::vector<btitstar::Arc>& out) override;
  /// Cached validity of the directed edge (Forward v -> y, Backward y -> v).
  bool isValid(btitstar::Direction d, btitstar::VertexId v, btitstar::VertexId y) override;

  /// Neighbours of v within the batch radius (GNAT query, uncached, v itself removed).
  void nearR(btitstar::VertexId v, std::vector<btitstar::VertexId>& out) const;
  /// The k nearest neighbours of v (GNAT query, uncached, v itself removed).
  void nearK(btitstar::VertexId v, std::vector<btitstar::VertexId>& out) const;
  /// c*(from, to), solved afresh (the adapter's steering cache is off).
  double steer(btitstar::VertexId from, btitstar::VertexId to) const;
  /// Validity of the edge from -> to along statesPerEdge states, checked afresh.
  bool validate(btitstar::VertexId from, btitstar::VertexId to) const;
  /// Forgets every cached neighbour set, cost and validity (a fresh search).
  void clearCaches();

  /// The PRM* radius of this batch (the planner's before a solution).
  double radius() const { return radius_; }
  /// The k of k-nearest for this batch.
  unsigned int k() const { return k_; }
  /// State of vertex v.
  const ompl::base::State* state(btitstar::VertexId v) const { return states_[v]; }
  /// The adapter (space information, objective).
  const algorithms::kinodynamic::KinodynamicSetup& setup() const { return *setup_; }
  /// The options it was built with.
  const LabGraphOptions& options() const { return options_; }

 private:
  static std::uint64_t pairKey(btitstar::VertexId from, btitstar::VertexId to) {
    return (static_cast<std::uint64_t>(from) << 32) | to;
  }
  const std::vector<btitstar::VertexId>& near(btitstar::VertexId v);
  double cachedCost(btitstar::VertexId from, btitstar::VertexId to);

  LabGraphOptions options_;
  std::unique_ptr<algorithms::kinodynamic::KinodynamicSetup> setup_;
  std::vector<ompl::base::State*> states_;
  std::array<std::vector<double>, 2> h_;
  std::shared_ptr<ompl::NearestNeighbors<btitstar::VertexId>> nearest_;
  std::unique_ptr<planners::MotionChecks> checks_;
  double radius_ = 0.0;
  unsigned int k_ = 0;
  std::vector<std::vector<btitstar::VertexId>> near_;
  std::vector<char> nearComputed_;
  std::unordered_map<std::uint64_t, double> costs_;
  std::unordered_map<std::uint64_t, bool> validity_;
};

}  // namespace btit::bench
