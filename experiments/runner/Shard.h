// --shard I/N: which deterministic part of an experiment's trials one run executes.
#pragma once

#include <string>

namespace btit::runner {

/// Shard I of N (1 <= index <= count); the whole experiment is 1/1.
struct Shard {
  long index = 1;  ///< I, 1-based.
  long count = 1;  ///< N.

  /// True when the trial with this ordinal belongs to the shard (ordinal mod N == I - 1).
  bool contains(long ordinal) const { return ordinal % count == index - 1; }
};

/// Parses "I/N"; throws InputError naming --shard and the text for anything else (3/2, 0/0,
/// 1/0, abc, ...).
Shard parseShard(const std::string& text);

}  // namespace btit::runner
