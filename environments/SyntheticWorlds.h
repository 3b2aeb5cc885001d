// Generated worlds for benchmarks and property tests: the same world every run for a seed.
#pragma once

#include <cstdint>

#include "environments/World.h"

namespace btit::environments {

/// Bounds of the paper's workspaces: 14 x 8 m in 2D, 18 x 10 x 8 m in 3D; robot radius 0.2.
World emptyWorld(int dimension);

/// emptyWorld with one wall across the middle of x that leaves gaps at both ends of y.
World oneWallWorld(int dimension);

/// emptyWorld with boxCount boxes of random centre, size (0.3 to 2 m a side) and, for every
/// other box, random rotation (yaw in 2D, rpy in 3D); deterministic for a given seed.
World clutteredWorld(int dimension, int boxCount, std::uint64_t seed);

}  // namespace btit::environments
