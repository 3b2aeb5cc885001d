// Termination policies of a BTIT* search (component C2), chosen by name.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/btitstar/SearchState.h"
#include "common/Registry.h"

namespace btit::btitstar {

/// Why a search ended.
enum class StopReason {
  QueuesEmpty,        ///< Both queues ran empty (the only end of `exhaustive` once C < inf).
  OneQueueEmpty,      ///< With no incumbent (C = inf) one queue ran empty: this graph has no path.
  Aborted,            ///< The caller's abort predicate fired (the planner ran out of time).
  FirstIntersection,  ///< The first improving meeting (Alg. 2 l. 18-19).
  TC1a,               ///< The smaller top key reached C (MEET_SPEC Sec. 3 TC1a; MM's U <= C).
  TC1b,               ///< The other top is not pivotal and its key reached C (TC1b).
  TC2,                ///< MEET's g-sum test on the two tops (TC2).
  TC3,                ///< MEET's over-the-midpoint certificate (TC3).
  TC4,                ///< MEET's before-the-midpoint certificate (TC4).
  TC5,                ///< MEET's plain-f certificate (TC5).
  TC6,                ///< MEET's post-incumbent certificate (TC6).
  MmBound,            ///< MM's rule U <= max(C_pr, fmin_F, fmin_B, gmin_F + gmin_B + eps).
};

/// Short name of a stop reason, e.g. "TC1a", "queues-empty".
const char* toString(StopReason reason);

/// The side the search is about to expand and both queue tops, given to a policy before each
/// expansion (MEET_SPEC Sec. 2: "pick side D; Ko, Po <- key and pivotal flag of the other top").
struct SideChoice {
  /// The side about to be expanded.
  Direction side = Direction::Forward;
  /// Top vertex of each queue (kNoVertex when that queue is empty), indexed by index(d).
  std::array<VertexId, 2> top{kNoVertex, kNoVertex};
  /// Key of each top (infinity for an empty queue: MEET_SPEC Sec. 1 "Loop end").
  std::array<double, 2> topKey{kInfinity, kInfinity};
  /// The smaller top key, k-underbar of MEET_SPEC Sec. 3.
  double minKey() const { return std::min(topKey[0], topKey[1]); }
};

/// Which of the two termination checks of one turn of the search loop (MEET_SPEC Sec. 2).
enum class CheckPhase {
  BeforeExpansion,  ///< TerminationPolicy::beforeExpansion
  AfterExpansion,   ///< TerminationPolicy::afterExpansion
};

/// The values a termination check compared with the incumbent cost C, by name (e.g. TC1a's
/// smaller top key "k_min"), as a policy explains them for a recording (`btit plan --record`).
/// Names are string literals; a name ending in '?' is a flag (1 or 0) that selects a condition
/// rather than a value compared with C. A policy adds at most kCapacity values (more are
/// dropped).
struct CheckValues {
  /// The most values one check may explain.
  static constexpr std::size_t kCapacity = 6;
  /// The names of the values, in the order added.
  std::array<const char*, kCapacity> names{};
  /// The values.
  std::array<double, kCapacity> values{};
  /// How many were added.
  std::size_t count = 0;
  /// Adds one named value (ignored beyond kCapacity).
  void add(const char* name, double value) {
    if (count < kCapacity) {
      names[count] = name;
      values[count] = value;
      ++count;
    }
  }
};

/// A termination policy: small hooks around the one search loop (the shape of a solver with a
/// fixed skeleton and virtual stopping hooks, as in Crocoddyl). A policy object serves one search
/// at a time; begin() resets it. Every hook has a no-op default so each policy overrides only what
/// it reads.
class TerminationPolicy {
 public:
  /// Virtual destructor: policies are used through this interface.
  virtual ~TerminationPolicy() = default;
  /// The registry name of the policy, e.g. "meet-safe".
  virtual std::string name() const = 0;
  /// Whether the policy is sound: on the searched graph it returns an optimal path (cost C* of
  /// Dijkstra on the valid arcs; with inflation e, at most e C*). exhaustive, meet-safe and mm
  /// are; meet, meet-tc2, first-intersection and first-intersection-then-meet are not
  /// (docs/MEET_SPEC.md Sec. 3). The oracle tests (tests/btitstar/OracleTest.cpp, every
  /// registered policy) and btit_theorem1 hold each policy to its answer.
  virtual bool isSound() const = 0;

  /// Called once when a search starts, after the roots are queued.
  virtual void begin(const SearchState& state) { (void)state; }
  /// Whether the search may skip successors whose key reaches C (MEET_SPEC Sec. 1 "Pruning").
  /// MM never prunes (MEET_SPEC Sec. 4): its g- and f-minima must see every open vertex.
  virtual bool permitsPruning() const { return true; }
  /// Whether a pruned successor still gets its g recorded (after its validity check) instead
  /// of being skipped before it: MEET reads the successors it prunes (s*, refine, post).
  virtual bool recordsPrunedSuccessors() const { return false; }
  /// Called when v enters (or is re-keyed in) the queue of d; for policies with own heaps.
  virtual void onQueued(const SearchState& state, Direction d, VertexId v) {
    (void)state, (void)d, (void)v;
  }
  /// Tested before every expansion once sides are chosen; a value ends the search.
  virtual std::optional<StopReason> beforeExpansion(const SearchState& state,
                                                    const SideChoice& choice) {
    (void)state, (void)choice;
    return std::nullopt;
  }
  /// Called when x is taken from the queue of d and closed, before its arcs are processed.
  virtual void onExpansionStart(const SearchState& state, Direction d, VertexId x) {
    (void)state, (void)d, (void)x;
  }
  /// Called when expanding x on d improved (and recorded) g_D(y); queued is false when y was
  /// pruned (its key reached C) but recorded because recordsPrunedSuccessors() is true.
  virtual void onSuccessor(const SearchState& state, Direction d, VertexId x, VertexId y,
                           bool queued) {
    (void)state, (void)d, (void)x, (void)y, (void)queued;
  }
  /// Called at a meeting of cost <= C found while expanding x on d at y; improving is false
  /// for an equal-cost meeting (MEET's tie quirk, MEET_SPEC Sec. 1). Returning true ends the
  /// search at once (first intersection, Alg. 2 l. 18-19); only an improving meeting may.
  virtual bool onMeeting(const SearchState& state, Direction d, VertexId x, VertexId y, double cost,
                         bool improving) {
    (void)state, (void)d, (void)x, (void)y, (void)cost, (void)improving;
    return false;
  }
  /// Tested after the expansion of x on d; a value ends the search.
  virtual std::optional<StopReason> afterExpansion(const SearchState& state, Direction d,
                                                   VertexId x) {
    (void)state, (void)d, (void)x;
    return std::nullopt;
  }
  /// What the check of phase just made (beforeExpansion with choice, or afterExpansion of
  /// choice.side's top) compared with C, for a recording: called only by a recorded search,
  /// right after that check, with the state it saw. It must not change what the policy decides
  /// later. Default: nothing compared (exhaustive, first-intersection).
  virtual void explainCheck(const SearchState& state, const SideChoice& choice, CheckPhase phase,
                            CheckValues& out) {
    (void)state, (void)choice, (void)phase, (void)out;
  }
};

/// One registered termination policy: the single place a policy is made known (docs/EXTENDING.md,
/// "A termination policy"). BTIT*'s `termination` parameter, `btit list termination`, the oracle
/// tests, the benchmarks and the ablation descriptors all read the registry.
struct TerminationPolicyEntry {
  /// Registry name, the value of BTIT*'s `termination` parameter, e.g. "meet-safe".
  std::string name;
  /// One line for listings and the documentation tables.
  std::string summary;
  /// Builds a fresh policy object whose name() is name.
  std::function<std::unique_ptr<TerminationPolicy>()> create;
};

/// The registry: the built-in policies (TerminationPolicy.cpp), then those a program added with
/// registerTerminationPolicy, in listing order.
const Registry<TerminationPolicyEntry>& terminationPolicies();

/// Adds a policy to the registry; a program that extends btit calls it before it builds any
/// planner (BTIT* reads the names when it is constructed). Throws InputError when the name is
/// taken or not one word, or when create() does not build a policy of that name.
void registerTerminationPolicy(TerminationPolicyEntry entry);

/// Registers Policy (default-constructible) under the name its objects give.
template <typename Policy>
void registerTerminationPolicy(std::string summary) {
  registerTerminationPolicy(
      {Policy().name(), std::move(summary), [] { return std::make_unique<Policy>(); }});
}

/// Builds the registered policy of the given name. Throws InputError naming the value and the
/// registered names for any other name.
std::unique_ptr<TerminationPolicy> makeTerminationPolicy(const std::string& name);

/// The registered names, in listing order.
std::vector<std::string> terminationPolicyNames();

/// The registered policies whose isSound() is true, in the order of terminationPolicyNames().
std::vector<std::string> soundTerminationPolicyNames();

}  // namespace btit::btitstar
