#include "algorithms/kinodynamic/TrajectoryMotionValidator.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <array>
#include <deque>
#include <utility>

#include "common/Error.h"

namespace btit::algorithms::kinodynamic {

namespace {

const double* valuesOf(const ompl::base::State* state) {
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

// The states of ranks below kOneByOne are checked one at a time: many invalid edges of real
// runs fail at rank 1, the midpoint (of the recorded edges in experiments/bench/data, 440 of
// the 896 invalid ones on lab_dir, 793 of 985 on lab_lq), and a block evaluates all of its
// states before its first invalid one is known. The ranks up to kProveFrom go in one block;
// from there on the trajectory's bounds proofs leave out the states they show valid, and the
// rest are evaluated in blocks of up to kBlock.
constexpr int kOneByOne = 4;
constexpr int kProveFrom = 8;
constexpr int kBlock = 64;
constexpr int kMaxRows = 32;      // state coordinates (Steering's limit)
constexpr int kMaxSegments = 16;  // pieces of the trajectory with a proof each

// The rank of each index in bisectionOrder(N), and the pieces of the indices 1..N: piece s
// holds the indices from first[s] to first[s + 1] - 1 (the last one up to N - 1).
// The tables are for the order last seen at that address with that size: the orders checked
// are bisectionOrder(N), the same for every vector of one size.
struct EdgeTables {
  const int* order = nullptr;
  std::size_t size = 0;
  std::vector<int> rankOf;
  int segments = 0;
  std::array<int, kMaxSegments + 1> first{};

  void update(const std::vector<int>& checkOrder) {
    if (checkOrder.data() == order && checkOrder.size() == size) return;
    order = checkOrder.data();
    size = checkOrder.size();
    const int n = static_cast<int>(size);
    rankOf.assign(static_cast<std::size_t>(n) + 1, 0);
    for (int rank = 0; rank < n; ++rank) rankOf[checkOrder[rank]] = rank;
    // About 16 states a piece: fewer, longer pieces are proven less often; more cost more
    // proofs than they save (chosen with callgrind on the recorded edges).
    segments = std::clamp(n / 16, 1, kMaxSegments);
    for (int s = 0; s <= segments; ++s) {
      first[s] = static_cast<int>(static_cast<long long>(s) * n / segments);
    }
  }
};

// One edge check's proofs and a block of states as rows of kBlock values with the answers
// per state; per thread, so that a check allocates nothing once the tables are built.
struct BlockScratch {
  EdgeTables tables;
  std::array<double, kBlock> times{};
  std::array<double, static_cast<std::size_t>(kMaxRows) * kBlock> values{};
  std::array<int, kMaxRows> coordinates{};
  std::array<std::uint8_t, kMaxRows> testBounds{};
  std::array<int, kBlock> ranks{};
  std::array<std::uint8_t, kBlock> valid{};
  std::array<std::uint8_t, kBlock> reached{};
  std::array<double, kMaxSegments + 1> segmentTimes{};
  std::array<std::array<double, kMaxSegments>, kMaxRows> lower{};
  std::array<std::array<double, kMaxSegments>, kMaxRows> upper{};
  std::array<std::uint8_t, kMaxSegments> freeSegment{};
  // Pieces whose positions are proven valid (not all their other coordinates' bounds): only
  // the coordinates not proven inside their bounds there are evaluated, and only their bounds
  // tested.
  std::array<std::uint8_t, kMaxSegments> freePositions{};
  std::array<std::array<int, kMaxRows>, kMaxSegments> unprovenCoordinates{};
  std::array<int, kMaxSegments> unproven{};
  std::array<int, kBlock> boundsRanks{};
};

// Proves pieces of the trajectory valid (scratch.freeSegment), given the rows its states
// need; false when the trajectory cannot be bounded. Piece s's states have indices between
// b = first[s] and b' = first[s + 1], so their times lie between b step and b' step (index *
// step grows with the index), where the trajectory bounds each row's coordinate; the box of
// those bounds must hold only valid states.
bool proveSegments(const KinodynamicValidityChecker& validity,
                   const dynamics::Trajectory& trajectory, const StateRows& rows, double step,
                   BlockScratch& scratch) {
  const EdgeTables& tables = scratch.tables;
  for (int s = 0; s <= tables.segments; ++s) scratch.segmentTimes[s] = tables.first[s] * step;
  for (int r = 0; r < rows.rows; ++r) {
    if (!trajectory.bounds(rows.coordinates[r], scratch.segmentTimes.data(), tables.segments + 1,
                           scratch.lower[r].data(), scratch.upper[r].data())) {
      return false;
    }
  }
  // A run of pieces is valid when the box around all of them is: one test for an edge in open
  // space; the runs that fail are halved down to single pieces.
  std::array<double, kMaxRows> lower;
  std::array<double, kMaxRows> upper;
  std::array<std::pair<int, int>, 2 * kMaxSegments> runs;
  int open = 0;
  runs[open++] = {0, tables.segments};
  while (open > 0) {
    const auto [from, to] = runs[--open];
    for (int r = 0; r < rows.rows; ++r) {
      lower[r] = *std::min_element(&scratch.lower[r][from], &scratch.lower[r][to]);
      upper[r] = *std::max_element(&scratch.upper[r][from], &scratch.upper[r][to]);
    }
    const bool valid = validity.boxValid(rows.coordinates, lower.data(), upper.data(), rows.rows);
    if (valid || to - from == 1) {
      std::fill(&scratch.freeSegment[from], &scratch.freeSegment[to], valid);
      std::fill(&scratch.freePositions[from], &scratch.freePositions[to], valid);
      const int positions = validity.positionDimension();
      if (!valid && rows.rows > positions &&
          validity.boxValid(rows.coordinates, lower.data(), upper.data(), positions)) {
        scratch.freePositions[from] = 1;
        int& count = scratch.unproven[from];
        count = 0;
        for (int r = positions; r < rows.rows; ++r) {
          if (!validity.coordinateWithin(rows.coordinates[r], lower[r], upper[r])) {
            scratch.unprovenCoordinates[from][count++] = rows.coordinates[r];
          }
        }
      }
    } else {
      const int middle = from + (to - from) / 2;
      runs[open++] = {middle, to};
      runs[open++] = {from, middle};
    }
  }
  return true;
}

}  // namespace

std::vector<int> bisectionOrder(int n) {
  std::vector<int> order;
  if (n < 1) {
    return order;
  }
  order.reserve(static_cast<std::size_t>(n));
  order.push_back(n);
  std::deque<std::pair<int, int>> intervals{{0, n}};
  while (!intervals.empty()) {
    const auto [low, high] = intervals.front();
    intervals.pop_front();
    if (high - low < 2) {
      continue;
    }
    const int mid = low + (high - low) / 2;
    order.push_back(mid);
    intervals.emplace_back(low, mid);
    intervals.emplace_back(mid, high);
  }
  return order;
}

TrajectoryMotionValidator::TrajectoryMotionValidator(
    const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const SteeringModel> model,
    std::shared_ptr<const KinodynamicValidityChecker> validity, int statesPerEdge, bool blockChecks)
    : ompl::base::MotionValidator(si),
      model_(std::move(model)),
      validity_(std::move(validity)),
      statesPerEdge_(statesPerEdge),
      blockChecks_(blockChecks),
      order_(bisectionOrder(statesPerEdge)) {
  if (statesPerEdge < 1) {
    throw InputError(
        describeInput("--states-per-edge", "",
                      "must be a positive integer, got " + std::to_string(statesPerEdge)));
  }
}

bool TrajectoryMotionValidator::checkMotion(const ompl::base::State* s1,
                                            const ompl::base::State* s2) const {
  // Every rank of the bisection order: the same states, in the same order, as any nested
  // sequence of checkRanks calls covering [0, N). Counted as one motion.
  return checkRanks(s1, s2, 0, statesPerEdge_) == statesPerEdge_;
}

int TrajectoryMotionValidator::checkRanks(const ompl::base::State* s1, const ompl::base::State* s2,
                                          int begin, int end) const {
  return checkRanks(s1, s2, begin, end, order_);
}

int TrajectoryMotionValidator::checkRanks(const ompl::base::State* s1, const ompl::base::State* s2,
                                          int begin, int end, const std::vector<int>& order) const {
  const int statesPerEdge = static_cast<int>(order.size());
  begin = std::clamp(begin, 0, statesPerEdge);
  end = std::clamp(end, begin, statesPerEdge);
  if (begin == end) {
    return end;
  }
  const double* x0 = valuesOf(s1);
  const double* x1 = valuesOf(s2);
  if (begin == 0 && observer_) {
    observer_(x0, x1);
  }
  const auto result = model_->solve(x0, x1);
  return blockChecks_ ? checkTrajectory(x0, x1, result, begin, end, order)
                      : checkTrajectoryOneByOne(x0, x1, result, begin, end, order);
}

int TrajectoryMotionValidator::checkTrajectory(const double* x0, const double* x1,
                                               const dynamics::SteerResult& result, int begin,
                                               int end, const std::vector<int>& order) const {
  const int statesPerEdge = static_cast<int>(order.size());
  begin = std::clamp(begin, 0, statesPerEdge);
  end = std::clamp(end, begin, statesPerEdge);
  if (begin == end) {
    return end;
  }
  std::uint64_t checked = 0;
  int firstInvalid = end;
  if (result.tau <= 0.0) {
    // checkMotion checks s2 alone; the other ranks stand for the same state.
    if (begin == 0) {
      checked = 1;
      if (!validity_->isValid(x1)) firstInvalid = 0;
    }
  } else {
    // Per-thread scratch: building the trajectory into reused storage allocates nothing (the
    // validator is const and may be shared by threads).
    thread_local dynamics::Trajectory trajectory;
    thread_local std::array<double, kMaxRows> x{};
    model_->trajectory(x0, x1, result, trajectory);
    const double step = result.tau / statesPerEdge;
    int rank = begin;
    std::uint64_t collisionChecks = 0;
    for (; rank < end && rank < kOneByOne; ++rank) {
      ++checked;
      const int index = order[static_cast<std::size_t>(rank)];
      const double* state = x1;
      if (index != statesPerEdge) {
        trajectory.state(index * step, x.data());
        state = x.data();
      }
      bool reached = false;
      const bool valid = validity_->isValidUncounted(state, reached);
      collisionChecks += reached;
      if (!valid) {
        firstInvalid = rank;
        break;
      }
    }
    validity_->countCollisionChecks(collisionChecks);
    if (firstInvalid == end && rank < end) {
      firstInvalid = checkBlocks(trajectory, x1, step, rank, end, order, checked);
    }
  }
  countDecided(checked, firstInvalid, end, statesPerEdge);
  return firstInvalid;
}

int TrajectoryMotionValidator::checkBlocks(const dynamics::Trajectory& trajectory, const double* x1,
                                           double step, int begin, int end,
                                           const std::vector<int>& order,
                                           std::uint64_t& checked) const {
  thread_local BlockScratch scratch;
  const int statesPerEdge = static_cast<int>(order.size());
  StateRows rows;
  rows.values = scratch.values.data();
  rows.stride = kBlock;
  rows.coordinates = scratch.coordinates.data();
  rows.testBounds = scratch.testBounds.data();
  // x1 stands for t = tau (as one state at a time): its coordinates without a row are tested
  // here, since the trajectory's bounds proofs do not cover x1's own values.
  const bool x1Inside = !validity_->checksStateBounds() || validity_->inStateBounds(x1);
  std::uint64_t collisionChecks = 0;
  int firstInvalid = end;
  bool firstReached = true;  // whether the first invalid state passed the state bounds
  int pending = 0;           // states in the block, of ranks scratch.ranks[0 .. pending)
  int pendingBounds = 0;     // states whose positions are valid, scratch.boundsRanks[...]
  // The smallest invalid rank so far.
  const auto keepFirstInvalid = [&](int count, const int* ranks) {
    for (int k = 0; k < count; ++k) {
      if (!scratch.valid[k] && ranks[k] < firstInvalid) {
        firstInvalid = ranks[k];
        firstReached = scratch.reached[k] != 0;
      }
    }
  };
  // Evaluates the coordinates of piece s not proven inside their bounds for the states in
  // boundsRanks and tests those bounds: a state inside them is valid, since its positions are
  // (it passed the state bounds, so its collision check counts).
  const auto flushBounds = [&](int s) {
    static const std::array<std::uint8_t, kMaxRows> kTested = [] {
      std::array<std::uint8_t, kMaxRows> all{};
      all.fill(1);
      return all;
    }();
    StateRows others;
    others.values = scratch.values.data();
    others.stride = kBlock;
    others.coordinates = scratch.unprovenCoordinates[s].data();
    others.testBounds = kTested.data();
    others.rows = scratch.unproven[s];
    for (int k = 0; k < pendingBounds; ++k) {
      scratch.times[k] = order[static_cast<std::size_t>(scratch.boundsRanks[k])] * step;
    }
    trajectory.states(scratch.times.data(), pendingBounds, others.coordinates, others.rows,
                      scratch.values.data(), kBlock);
    validity_->inStateBounds(others, pendingBounds, scratch.valid.data());
    std::copy(scratch.valid.begin(), scratch.valid.begin() + pendingBounds,
              scratch.reached.begin());
    keepFirstInvalid(pendingBounds, scratch.boundsRanks.data());
    pendingBounds = 0;
  };
  // Evaluates and tests the pending states.
  const auto flush = [&] {
    int x1Column = -1;
    for (int k = 0; k < pending; ++k) {
      const int index = order[static_cast<std::size_t>(scratch.ranks[k])];
      if (index == statesPerEdge) x1Column = k;
      scratch.times[k] = index * step;
    }
    trajectory.states(scratch.times.data(), pending, rows.coordinates, rows.rows,
                      scratch.values.data(), kBlock);
    if (x1Column >= 0) {
      for (int r = 0; r < rows.rows; ++r) {
        scratch.values[static_cast<std::size_t>(r) * kBlock + x1Column] = x1[rows.coordinates[r]];
      }
    }
    validity_->isValid(rows, pending, scratch.valid.data(), scratch.reached.data());
    if (x1Column >= 0 && !x1Inside) {
      scratch.valid[x1Column] = 0;
      scratch.reached[x1Column] = 0;
    }
    keepFirstInvalid(pending, scratch.ranks.data());
    pending = 0;
  };

  // The ranks before kProveFrom: one block, every coordinate evaluated.
  int rank = begin;
  if (rank < kProveFrom) {
    rows.rows = validity_->rowsFor(nullptr, scratch.coordinates.data(), scratch.testBounds.data());
    for (; rank < end && rank < kProveFrom; ++rank) scratch.ranks[pending++] = rank;
    flush();
  }
  // The later ranks, once the edge has survived those: the states of pieces not proven valid,
  // in index order. The first invalid one in rank order is the smallest invalid rank of all.
  if (firstInvalid == end && rank < end) {
    const int from = rank;
    rows.rows =
        validity_->rowsFor(&trajectory, scratch.coordinates.data(), scratch.testBounds.data());
    scratch.tables.update(order);
    const EdgeTables& tables = scratch.tables;
    const bool proofs = proveSegments(*validity_, trajectory, rows, step, scratch);
    const auto add = [&](int index, int positionsValidIn) {
      const int r = tables.rankOf[index];
      if (r < from || r >= end) return;
      if (positionsValidIn >= 0) {
        scratch.boundsRanks[pendingBounds++] = r;
        if (pendingBounds == kBlock) flushBounds(positionsValidIn);
      } else {
        scratch.ranks[pending++] = r;
        if (pending == kBlock) flush();
      }
    };
    for (int s = 0; s < tables.segments; ++s) {
      if (proofs && scratch.freeSegment[s]) continue;
      const int positionsValidIn = proofs && scratch.freePositions[s] ? s : -1;
      const int last = s + 1 == tables.segments ? statesPerEdge - 1 : tables.first[s + 1] - 1;
      for (int index = std::max(tables.first[s], 1); index <= last; ++index) {
        add(index, positionsValidIn);
      }
      if (pendingBounds > 0) flushBounds(s);
    }
    add(statesPerEdge, -1);  // x1, evaluated as itself
    if (pending > 0) flush();
  }
  // Every rank from begin up to the first invalid one is checked; each passed the state bounds
  // (a state of a proven piece did) except possibly the first invalid one.
  const int last = firstInvalid < end ? firstInvalid + 1 : end;
  checked += static_cast<std::uint64_t>(last - begin);
  collisionChecks += static_cast<std::uint64_t>(last - begin) - (firstReached ? 0 : 1);
  validity_->countCollisionChecks(collisionChecks);
  return firstInvalid;
}

int TrajectoryMotionValidator::checkTrajectoryOneByOne(const double* x0, const double* x1,
                                                       const dynamics::SteerResult& result,
                                                       int begin, int end,
                                                       const std::vector<int>& order) const {
  const int statesPerEdge = static_cast<int>(order.size());
  begin = std::clamp(begin, 0, statesPerEdge);
  end = std::clamp(end, begin, statesPerEdge);
  if (begin == end) {
    return end;
  }
  std::uint64_t checked = 0;
  int firstInvalid = end;
  if (result.tau <= 0.0) {
    if (begin == 0) {
      checked = 1;
      if (!validity_->isValid(x1)) firstInvalid = 0;
    }
  } else {
    const dynamics::Trajectory trajectory = model_->trajectory(x0, x1, result);
    std::vector<double> x(static_cast<std::size_t>(model_->stateDimension()));
    const double step = result.tau / statesPerEdge;
    for (int rank = begin; rank < end; ++rank) {
      ++checked;
      const int index = order[static_cast<std::size_t>(rank)];
      const double* state = x1;
      if (index != statesPerEdge) {
        trajectory.state(index * step, x.data());
        state = x.data();
      }
      if (!validity_->isValid(state)) {
        firstInvalid = rank;
        break;
      }
    }
  }
  countDecided(checked, firstInvalid, end, statesPerEdge);
  return firstInvalid;
}

void TrajectoryMotionValidator::countDecided(std::uint64_t checked, int firstInvalid, int end,
                                             int statesPerEdge) const {
  stateChecks_.fetch_add(checked, std::memory_order_relaxed);
  // The edge is decided (an invalid state, or its last rank checked valid): one motion.
  if (firstInvalid < end || end == statesPerEdge) {
    motionChecks_.fetch_add(1, std::memory_order_relaxed);
    if (firstInvalid < end) {
      ++invalid_;
    } else {
      ++valid_;
    }
  }
}

bool TrajectoryMotionValidator::checkMotion(
    const ompl::base::State* s1, const ompl::base::State* s2,
    std::pair<ompl::base::State*, double>& lastValid) const {
  motionChecks_.fetch_add(1, std::memory_order_relaxed);
  const double* x0 = valuesOf(s1);
  const double* x1 = valuesOf(s2);
  if (observer_) {
    observer_(x0, x1);
  }
  const auto result = model_->solve(x0, x1);
  const auto trajectory = model_->trajectory(x0, x1, result);
  const int n = model_->stateDimension();
  std::vector<double> x(static_cast<std::size_t>(n));
  const int count = result.tau <= 0.0 ? 1 : statesPerEdge_;
  const double step = result.tau / count;
  std::uint64_t checked = 0;
  int firstInvalid = 0;
  for (int index = 1; index <= count; ++index) {
    ++checked;
    const double* state = x1;
    if (index != count) {
      trajectory.state(index * step, x.data());
      state = x.data();
    }
    if (!validity_->isValid(state)) {
      firstInvalid = index;
      break;
    }
  }
  stateChecks_.fetch_add(checked, std::memory_order_relaxed);
  if (firstInvalid == 0) {
    ++valid_;
    return true;
  }
  const int lastValidIndex = firstInvalid - 1;
  if (lastValid.first != nullptr) {
    double* out = lastValid.first->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    if (lastValidIndex == 0) {
      std::copy(x0, x0 + n, out);
    } else {
      trajectory.state(lastValidIndex * step, out);
    }
  }
  lastValid.second = static_cast<double>(lastValidIndex) / count;
  ++invalid_;
  return false;
}

}  // namespace btit::algorithms::kinodynamic
