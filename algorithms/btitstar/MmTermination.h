// MM's stopping rule (Holte, Felner, Sharon, Sturtevant, AAAI 2016; MEET_SPEC Sec. 4) with
// per-direction heaps, so each check is O(1) amortised and each update O(log n).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <queue>
#include <string>
#include <vector>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// `mm`: before each expansion stop when U <= max(C_pr, fmin_F, fmin_B, gmin_F + gmin_B + eps),
/// with C_pr = min(prmin_F, prmin_B), pr = max(f, 2g), minima over each open list and eps the
/// graph's minimumArcCost() (0 when the graph cannot bound its arc costs, which keeps the rule
/// sound; in a continuous RGG the shortest edge tends to 0 anyway). Sound for any expansion
/// order: a cheaper path keeps u open forward and v open backward, u before v, with optimal g,
/// which bounds every term by C*. MM never prunes, so every open vertex is seen.
class MmTermination : public TerminationPolicy {
 public:
  /// "mm".
  std::string name() const override { return "mm"; }
  /// Sound for any expansion order (see above).
  bool isSound() const override { return true; }
  /// MM never prunes (MEET_SPEC Sec. 4): its minima need every open vertex.
  bool permitsPruning() const override { return false; }
  /// Clears the heaps and reads epsilon from the state.
  void begin(const SearchState& state) override;
  /// Pushes v's pr, f and g into the heaps of d.
  void onQueued(const SearchState& state, Direction d, VertexId v) override;
  /// MM's rule.
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const SideChoice& choice) override;
  /// The terms of MM's bound before an expansion, once U < inf: "C_pr", "fmin_F", "fmin_B",
  /// "gmin_F+gmin_B+eps" and their maximum "bound", compared with U = C.
  void explainCheck(const SearchState& state, const SideChoice& choice, CheckPhase phase,
                    CheckValues& out) override;

 private:
  struct Entry {
    double value;
    double g;  // g when pushed: the entry is stale once g_D(vertex) differs or it is closed
    VertexId vertex;
  };
  struct Greater {
    bool operator()(const Entry& a, const Entry& b) const { return a.value > b.value; }
  };
  using Heap = std::priority_queue<Entry, std::vector<Entry>, Greater>;
  enum Measure { kPr, kF, kG, kMeasures };

  double minimum(const SearchState& state, Direction d, Measure m);
  // The terms of the bound and their maximum (the tops made live by beforeExpansion).
  struct Bound {
    double cPr, fMinF, fMinB, gSum, value;
  };
  Bound bound(const SearchState& state);

  double epsilon_ = 0.0;
  std::array<std::array<Heap, kMeasures>, 2> heaps_;
};

}  // namespace btit::btitstar
