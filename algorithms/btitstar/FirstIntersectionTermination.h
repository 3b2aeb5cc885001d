// The `first-intersection` termination policy of the paper's Alg. 2 (l. 18-19).
#pragma once

#include <string>

#include "algorithms/btitstar/TerminationPolicy.h"

namespace btit::btitstar {

/// `first-intersection`: stop at the first improving meeting of the two trees (Alg. 2 l. 18-19),
/// in every search. Not sound: the first path to close is rarely the cheapest.
class FirstIntersectionTermination : public TerminationPolicy {
 public:
  /// "first-intersection".
  std::string name() const override { return "first-intersection"; }
  /// Not sound: it returns the first path found.
  bool isSound() const override { return false; }
  /// Ends the search at the first improving meeting.
  bool onMeeting(const SearchState&, Direction, VertexId, VertexId, double,
                 bool improving) override {
    return improving;
  }
};

}  // namespace btit::btitstar
