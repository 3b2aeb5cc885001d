// The `exhaustive` termination policy: no early stop at all.
#pragma once

#include <string>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// `exhaustive`: search until both queues are empty (pruning against C still applies). Sound:
/// with consistent heuristics a successor whose key reaches C lies on no cheaper path, so the
/// optimum survives pruning (MEET_SPEC Sec. 1 "Pruning", "Loop end").
class ExhaustiveTermination : public TerminationPolicy {
 public:
  /// "exhaustive".
  std::string name() const override { return "exhaustive"; }
  /// Sound: only empty queues end the search.
  bool isSound() const override { return true; }
};

}  // namespace btit::btitstar
