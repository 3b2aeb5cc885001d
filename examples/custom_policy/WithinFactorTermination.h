// A termination policy of one's own: TC1a relaxed by a factor, defined outside btit's tree
// against the installed package (docs/EXTENDING.md, "A termination policy in a program of one's
// own").
#pragma once

#include <btit/btit.h>

#include <optional>
#include <string>

namespace example {

/// `meet-safe-within-5pct`: stop before an expansion once the smaller top key reaches C / w,
/// w = 1.05. meet-safe (TC1a) stops when it reaches C, which proves C optimal on the batch's
/// graph; stopping at C / w proves only C <= w C*: any path cheaper than C / w would still have
/// an open frontier vertex with a key <= its cost (the argument of TC1a in
/// algorithms/btitstar/README.md, "Why the sound ones are sound"). So the batch's cost is within
/// 5% of its optimum, and the search stops no later than meet-safe's on the same graph.
class WithinFactorTermination : public btit::btitstar::TerminationPolicy {
 public:
  /// The factor w >= 1 the batch's cost may exceed its optimum by.
  static constexpr double kFactor = 1.05;

  std::string name() const override { return "meet-safe-within-5pct"; }
  /// Not sound in btit's sense (optimal on the batch's graph): within kFactor of it.
  bool isSound() const override { return false; }
  /// TC1a with C / w for C; reported as TC1a, the condition it relaxes.
  std::optional<btit::btitstar::StopReason> beforeExpansion(
      const btit::btitstar::SearchState& state, const btit::btitstar::SideChoice& choice) override {
    const double cost = state.incumbentCost();
    if (cost < btit::kInfinity && choice.minKey() * kFactor >= cost) {
      return btit::btitstar::StopReason::TC1a;
    }
    return std::nullopt;
  }
  /// What the check compared, for a recording (`custom_btit plan --record`): C / w against the
  /// smaller top key.
  void explainCheck(const btit::btitstar::SearchState& state,
                    const btit::btitstar::SideChoice& choice, btit::btitstar::CheckPhase phase,
                    btit::btitstar::CheckValues& out) override {
    if (phase == btit::btitstar::CheckPhase::BeforeExpansion &&
        state.incumbentCost() < btit::kInfinity) {
      out.add("k_min", choice.minKey());
      out.add("C/w", state.incumbentCost() / kFactor);
    }
  }
};

/// Registers the policy with btit (before any planner is built).
inline void registerWithinFactorTermination() {
  btit::btitstar::registerTerminationPolicy<WithinFactorTermination>(
      "TC1a relaxed by w = 1.05: before an expansion, min top key >= C / 1.05 (a batch's cost "
      "within 5% of its optimum)");
}

}  // namespace example
