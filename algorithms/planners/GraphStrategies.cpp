#include "algorithms/planners/GraphStrategies.h"

namespace btit::planners {

const Registry<SamplingEntry>& samplingStrategies() {
  static const Registry<SamplingEntry> strategies(
      "sampling strategy", "sampling",
      {
          {"informed",
           "only states whose admissible start -> x -> goal cost beats the incumbent (the "
           "paper's)",
           Sampling::Informed},
          {"uniform", "uniform in the state bounds; no informed sampler needed", Sampling::Uniform},
      });
  return strategies;
}

const Registry<ConnectionEntry>& connectionStrategies() {
  static const Registry<ConnectionEntry> strategies(
      "connection strategy", "connection",
      {
          {"r-disc", "every vertex within PRM*'s radius, rewire factor eta (the paper's)",
           Connection::RDisc},
          {"k-nearest", "the k = ceil(eta (e + e/d) log n) nearest, symmetrised into one graph",
           Connection::KNearest},
      });
  return strategies;
}

}  // namespace btit::planners
