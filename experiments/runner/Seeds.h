// Per-trial seeds: each (configuration label, trial index) gets its own seed, derived from the
// experiment's base seed, so that a trial is reproducible alone, in any order, on any shard.
#pragma once

#include <cstdint>
#include <string>

namespace btit::runner {

/// A seed in [1, 2^31 - 1] that is a fixed function of (base, label, trial): FNV-1a over the
/// three, finished by SplitMix64. Zero is avoided because OMPL treats it specially.
std::uint32_t deriveSeed(std::uint32_t base, const std::string& label, long trial);

}  // namespace btit::runner
