// The trajectory's block evaluation and its bounds proofs, as the motion validator's block
// check uses them: states() gives state()'s values, and staysWithin() and bounds() bound every
// value state() computes (checked on dense samples), while proving something often enough.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "dynamics/Steering.h"
#include "tests/dynamics/SteeringTestUtil.h"

namespace btit::dynamics {
namespace {

const char* const kSystems[] = {"double_integrator_2d", "double_integrator_3d",
                                "linearized_quadrotor"};

struct RandomEdge {
  Trajectory trajectory;
  double tau = 0.0;
};

RandomEdge randomEdge(const Steering& steering, std::mt19937_64& rng) {
  const Eigen::VectorXd x0 = testing::randomState(steering.system(), rng);
  const Eigen::VectorXd x1 = testing::randomState(steering.system(), rng);
  RandomEdge edge{steering.trajectory(x0, x1), 0.0};
  edge.tau = edge.trajectory.duration();
  return edge;
}

TEST(TrajectoryBlock, StatesAreStateValues) {
  for (const char* name : kSystems) {
    const Steering steering(makeSystem(name));
    const int n = steering.system().stateDimension();
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    // Every other coordinate, backwards: a subset in another order.
    std::vector<int> some;
    for (int i = n - 1; i >= 0; i -= 2) some.push_back(i);
    for (int edge = 0; edge < 100; ++edge) {
      const RandomEdge e = randomEdge(steering, rng);
      // 150 times: more than one chunk, some before 0 and after tau, both ends exactly.
      std::vector<double> times(150);
      for (std::size_t k = 0; k < times.size(); ++k) times[k] = (1.2 * unit(rng) - 0.1) * e.tau;
      times[0] = 0.0;
      times[1] = e.tau;
      for (const std::vector<int>* coordinates : {&all, &some}) {
        const int rows = static_cast<int>(coordinates->size());
        std::vector<double> out(rows * times.size());
        e.trajectory.states(times.data(), static_cast<int>(times.size()), coordinates->data(), rows,
                            out.data(), times.size());
        std::vector<double> x(n);
        for (std::size_t k = 0; k < times.size(); ++k) {
          e.trajectory.state(times[k], x.data());
          for (int r = 0; r < rows; ++r) {
            ASSERT_EQ(out[r * times.size() + k], x[(*coordinates)[r]])
                << name << ": coordinate " << (*coordinates)[r] << " at t = " << times[k];
          }
        }
      }
    }
  }
}

// The values state() takes at many times in [t0, t1] (both ends included).
std::vector<double> samples(const Trajectory& trajectory, int i, double t0, double t1, int count) {
  std::vector<double> x(trajectory.state(0.0).size());
  std::vector<double> values;
  for (int k = 0; k <= count; ++k) {
    trajectory.state(t0 + (t1 - t0) * k / count, x.data());
    values.push_back(x[i]);
  }
  return values;
}

TEST(TrajectoryBlock, StaysWithinHoldsAtEverySampleAndProvesMost) {
  for (const char* name : kSystems) {
    const Steering steering(makeSystem(name));
    const int n = steering.system().stateDimension();
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> slack(-0.05, 0.3);
    int proven = 0;
    int refused = 0;
    for (int edge = 0; edge < 200; ++edge) {
      const RandomEdge e = randomEdge(steering, rng);
      for (int i = 0; i < n; ++i) {
        const std::vector<double> values = samples(e.trajectory, i, 0.0, e.tau, 2000);
        const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
        const double width = *highest - *lowest + 1e-3;
        // Bounds around the sampled range, sometimes tighter than it: then nothing is proven.
        const double lower = *lowest - slack(rng) * width;
        const double upper = *highest + slack(rng) * width;
        if (!e.trajectory.staysWithin(i, lower, upper)) {
          ++refused;
          continue;
        }
        ++proven;
        ASSERT_GE(*lowest, lower) << name << ": coordinate " << i;
        ASSERT_LE(*highest, upper) << name << ": coordinate " << i;
      }
    }
    EXPECT_GT(proven, 5 * n) << name;
    EXPECT_GT(refused, 5 * n) << name;
  }
}

TEST(TrajectoryBlock, BoundsHoldBetweenPartitionTimes) {
  for (const char* name : kSystems) {
    const Steering steering(makeSystem(name));
    const int n = steering.system().stateDimension();
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int pieces = 0;
    int tight = 0;  // pieces whose bounds are within twice their sampled range (plus a little)
    for (int edge = 0; edge < 100; ++edge) {
      const RandomEdge e = randomEdge(steering, rng);
      // An ascending partition of [0, 1.05 tau] into 12 pieces of random lengths.
      std::vector<double> times(13);
      for (double& t : times) t = 1.05 * e.tau * unit(rng);
      std::sort(times.begin(), times.end());
      times.front() = 0.0;
      std::vector<double> lower(12);
      std::vector<double> upper(12);
      for (int i = 0; i < n; ++i) {
        ASSERT_TRUE(e.trajectory.bounds(i, times.data(), 13, lower.data(), upper.data())) << name;
        for (int s = 0; s < 12; ++s) {
          const std::vector<double> values = samples(e.trajectory, i, times[s], times[s + 1], 200);
          const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
          ASSERT_GE(*lowest, lower[s]) << name << ": coordinate " << i << ", piece " << s;
          ASSERT_LE(*highest, upper[s]) << name << ": coordinate " << i << ", piece " << s;
          const double range = *highest - *lowest;
          ++pieces;
          tight += upper[s] - lower[s] <= 2.0 * range + 1e-9 * (1.0 + std::abs(*highest));
        }
      }
    }
    // Not vacuous: the bounds are mostly near the range, not merely huge.
    EXPECT_GT(tight, pieces / 2) << name;
  }
}

TEST(TrajectoryBlock, BoundsRefuseDescendingOrNanTimes) {
  const Steering steering(makeSystem("double_integrator_2d"));
  std::mt19937_64 rng(44);
  const RandomEdge e = randomEdge(steering, rng);
  double lower[2];
  double upper[2];
  const double descending[3] = {0.0, 0.6 * e.tau, 0.3 * e.tau};
  EXPECT_FALSE(e.trajectory.bounds(0, descending, 3, lower, upper));
  const double withNan[3] = {0.0, std::numeric_limits<double>::quiet_NaN(), e.tau};
  EXPECT_FALSE(e.trajectory.bounds(0, withNan, 3, lower, upper));
  const double fine[3] = {0.0, 0.3 * e.tau, e.tau};
  EXPECT_TRUE(e.trajectory.bounds(0, fine, 3, lower, upper));
}

}  // namespace
}  // namespace btit::dynamics
