// The sampling and connection strategies of the random geometric graph BTIT* searches, each in
// one table: BTIT*'s `sampling` and `connection` parameters, `btit list`, the ablation
// descriptors and the documentation tables are derived from these tables.
#pragma once

#include <string>

#include "common/Registry.h"

namespace btit::planners {

/// How a batch's samples are drawn (the paper's component C3).
enum class Sampling {
  Informed,  ///< the objective's informed sampler: only states with h_S + h_G < C
  Uniform,   ///< the space's uniform sampler (pruning still drops useless samples)
};

/// One sampling strategy: its name (the value of `sampling`), a line for listings, and the
/// graph's mode it selects.
struct SamplingEntry {
  std::string name;
  std::string summary;
  Sampling value = Sampling::Informed;
};

/// The sampling strategies, the paper's first. Each is a code path of RandomGeometricGraph
/// (its constructor's informedSampling), so a new one is a change there and a line here.
const Registry<SamplingEntry>& samplingStrategies();

/// How a vertex's neighbours are chosen.
enum class Connection {
  RDisc,     ///< every vertex within the radius (PRM*'s, from the informed measure)
  KNearest,  ///< the k nearest, symmetrised (k = ceil(eta (e + e/d) log n))
};

/// One connection strategy: its name (the value of `connection`), a line for listings, and the
/// graph's mode it selects.
struct ConnectionEntry {
  std::string name;
  std::string summary;
  Connection value = Connection::RDisc;
};

/// The connection strategies, the paper's first. Each is a code path of RandomGeometricGraph
/// (setUseKNearest), so a new one is a change there and a line here.
const Registry<ConnectionEntry>& connectionStrategies();

}  // namespace btit::planners
