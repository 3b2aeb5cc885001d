// The two searches of BTIT*: forward from the start, backward (reversed arcs) from the goal.
#pragma once

#include <cstddef>

namespace btit::btitstar {

/// Which of the two searches a quantity belongs to. Every step of BTIT* is written once and
/// parameterised by a Direction instead of being copied for each search (paper, Sec. IV-A:
/// "the backward search operations follow symmetrically").
enum class Direction { Forward, Backward };

/// The other search.
constexpr Direction opposite(Direction d) {
  return d == Direction::Forward ? Direction::Backward : Direction::Forward;
}

/// Index of d into per-direction arrays: 0 for Forward, 1 for Backward.
constexpr std::size_t index(Direction d) {
  return d == Direction::Forward ? 0 : 1;
}

/// Both directions, Forward first, for loops over the two searches.
inline constexpr Direction kDirections[2] = {Direction::Forward, Direction::Backward};

/// "forward" or "backward", for messages and tables.
constexpr const char* toString(Direction d) {
  return d == Direction::Forward ? "forward" : "backward";
}

}  // namespace btit::btitstar
