#include "algorithms/kinodynamic/SteeringModel.h"

#include <algorithm>
#include <cstring>
#include <utility>

namespace btit::algorithms::kinodynamic {

namespace {

// Mixes the bit patterns of the 2 n coordinates (splitmix64 finaliser per word).
std::uint64_t hashEdge(const double* x0, const double* x1, int n) {
  std::uint64_t hash = 0x9e3779b97f4a7c15ULL;
  const auto mix = [&hash](double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    hash ^= bits + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
    hash ^= hash >> 30;
    hash *= 0xbf58476d1ce4e5b9ULL;
    hash ^= hash >> 27;
  };
  for (int i = 0; i < n; ++i) {
    mix(x0[i]);
  }
  for (int i = 0; i < n; ++i) {
    mix(x1[i]);
  }
  return hash ^ (hash >> 31);
}

}  // namespace

SteeringModel::SteeringModel(Problem problem, std::size_t cacheSize)
    : problem_(std::move(problem)), steering_(problem_.system) {
  if (cacheSize == 0) {
    return;
  }
  std::size_t slots = 1;
  while (slots < cacheSize) {
    slots <<= 1;
  }
  mask_ = slots - 1;
  keys_.assign(slots * 2 * static_cast<std::size_t>(stateDimension()), 0.0);
  results_.resize(slots);
  filled_.assign(slots, 0);
}

dynamics::SteerResult SteeringModel::solve(const double* x0, const double* x1) const {
  calls_.fetch_add(1, std::memory_order_relaxed);
  if (filled_.empty()) {
    solves_.fetch_add(1, std::memory_order_relaxed);
    return steering_.solve(x0, x1);
  }
  const int n = stateDimension();
  const std::size_t slot = hashEdge(x0, x1, n) & mask_;
  double* key = keys_.data() + slot * 2 * static_cast<std::size_t>(n);
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(double);
  if (filled_[slot] && std::memcmp(key, x0, bytes) == 0 && std::memcmp(key + n, x1, bytes) == 0) {
    return results_[slot];
  }
  solves_.fetch_add(1, std::memory_order_relaxed);
  const auto result = steering_.solve(x0, x1);
  std::copy(x0, x0 + n, key);
  std::copy(x1, x1 + n, key + n);
  results_[slot] = result;
  filled_[slot] = 1;
  return result;
}

}  // namespace btit::algorithms::kinodynamic
