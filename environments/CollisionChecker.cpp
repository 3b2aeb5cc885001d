#include "environments/CollisionChecker.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace btit::environments {

namespace {

/// One box prepared for the fast test: its frame, half sides, and its world AABB grown by the
/// robot radius (a cheap reject before the exact test).
struct FastBox {
  std::array<double, 3> center{};
  /// axes[k] is the box's k-th axis in world coordinates (column k of the rotation).
  std::array<std::array<double, 3>, 3> axes{};
  std::array<double, 3> half{};
  std::array<double, 3> lo{};
  std::array<double, 3> hi{};
};

/// Exact sphere-versus-oriented-box test: squared distance from the centre to the box, in the
/// box frame, compared with r^2; equality (touching) collides, as in FCL's sphereBoxIntersect.
template <int D>
inline bool sphereTouchesBox(const FastBox& box, const double* p, double radiusSquared) {
  for (int i = 0; i < D; ++i) {
    if (p[i] < box.lo[i] || p[i] > box.hi[i]) {
      return false;
    }
  }
  std::array<double, D> offset{};
  for (int i = 0; i < D; ++i) {
    offset[i] = p[i] - box.center[i];
  }
  double squaredDistance = 0.0;
  for (int k = 0; k < D; ++k) {
    double local = 0.0;
    for (int i = 0; i < D; ++i) {
      local += box.axes[k][i] * offset[i];
    }
    const double excess = std::abs(local) - box.half[k];
    if (excess > 0.0) {
      squaredDistance += excess * excess;
    }
  }
  return squaredDistance <= radiusSquared;
}

/// True when no point of the axis-aligned box [lower, upper] is within the radius of box,
/// shown along one of box's own axes (its projection stays farther than half + radius from
/// the box's centre, with a margin that covers the rounding of this test and of
/// sphereTouchesBox's: a position in the box is then never found touching).
template <int D>
bool apartAlongBoxAxes(const FastBox& box, const double* lower, const double* upper,
                       double radius) {
  double centre[D];
  double extent[D];
  double scale = 1.0 + radius;
  for (int i = 0; i < D; ++i) {
    centre[i] = 0.5 * (lower[i] + upper[i]);
    extent[i] = 0.5 * (upper[i] - lower[i]);
    scale += std::abs(centre[i]) + extent[i] + std::abs(box.center[i]) + box.half[i];
  }
  const double margin = 1e-9 * scale;
  for (int k = 0; k < D; ++k) {
    double distance = 0.0;
    double reach = 0.0;
    for (int i = 0; i < D; ++i) {
      distance += box.axes[k][i] * (centre[i] - box.center[i]);
      reach += std::abs(box.axes[k][i]) * extent[i];
    }
    if (std::abs(distance) - reach > box.half[k] + radius + margin) {
      return true;
    }
  }
  return false;
}

/// Stops FCL's broad phase at the first narrow-phase contact.
struct FclQuery {
  fcl::CollisionRequestd request;
  bool hit = false;
};

bool stopAtFirstContact(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* query = static_cast<FclQuery*>(data);
  fcl::CollisionResultd result;
  if (fcl::collide(a, b, query->request, result) > 0) {
    query->hit = true;
  }
  return query->hit;
}

}  // namespace

struct CollisionChecker::Impl {
  World world;
  CollisionBackend backend = CollisionBackend::Fast;
  int dimension = 2;
  double radius = 0.0;
  /// Bounds shrunk by the radius: the sphere is inside when its centre is inside these.
  std::array<double, 3> centreLower{};
  std::array<double, 3> centreUpper{};
  std::atomic<std::uint64_t> checks{0};

  std::vector<FastBox> fastBoxes;
  /// Uniform grid over the bounds; cell c lists the boxes whose grown shape may reach it, in
  /// cellBoxes[cellStart[c] .. cellStart[c + 1]).
  std::array<double, 3> gridLower{};
  std::array<double, 3> inverseCell{};
  std::array<int, 3> cells{1, 1, 1};
  std::vector<std::uint32_t> cellStart;
  std::vector<std::uint32_t> cellBoxes;

  std::vector<std::unique_ptr<fcl::CollisionObjectd>> fclObjects;
  fcl::DynamicAABBTreeCollisionManagerd fclManager;

  Impl(World w, CollisionBackend b);
  void buildFast();
  void buildGrid();
  void buildFcl();
  template <int D>
  bool fastTouches(const double* p) const;
  template <int D>
  void fastValidity(const double* positions, std::size_t stride, int count,
                    const std::uint8_t* consider, std::uint8_t* valid) const;
  bool fclTouches(const double* p) const;
  bool centreInside(const double* p) const {
    for (int i = 0; i < dimension; ++i) {
      if (!(p[i] >= centreLower[i] && p[i] <= centreUpper[i])) {
        return false;
      }
    }
    return true;
  }
};

CollisionChecker::Impl::Impl(World w, CollisionBackend b)
    : world(std::move(w)), backend(b), dimension(world.dimension), radius(world.robotRadius) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument("CollisionChecker: dimension must be 2 or 3");
  }
  if (world.lower.size() != dimension || world.upper.size() != dimension) {
    throw std::invalid_argument("CollisionChecker: bounds must have dimension entries");
  }
  if (!(radius >= 0.0)) {
    throw std::invalid_argument("CollisionChecker: robot radius must be non-negative");
  }
  for (const Box& box : world.boxes) {
    // The 2D fast path works in the plane; a box tilted out of it would disagree with FCL.
    if (dimension == 2 && (box.center.z() != 0.0 || std::abs(box.rotation(2, 2) - 1.0) > 1e-12)) {
      throw std::invalid_argument(
          "CollisionChecker: 2D boxes must lie in z = 0 and rotate about z only");
    }
  }
  for (int i = 0; i < dimension; ++i) {
    centreLower[i] = world.lower[i] + radius;
    centreUpper[i] = world.upper[i] - radius;
  }
  if (backend == CollisionBackend::Fast) {
    buildFast();
  } else {
    buildFcl();
  }
}

void CollisionChecker::Impl::buildFast() {
  fastBoxes.reserve(world.boxes.size());
  for (const Box& box : world.boxes) {
    FastBox fast;
    const Eigen::Vector3d half = box.size / 2.0;
    const Eigen::Vector3d reach = box.rotation.cwiseAbs() * half;
    for (int i = 0; i < 3; ++i) {
      fast.center[i] = box.center[i];
      fast.half[i] = half[i];
      for (int k = 0; k < 3; ++k) {
        fast.axes[k][i] = box.rotation(i, k);
      }
      // The margin keeps rounding in the reject test from ever hiding a true contact.
      const double margin = 1e-9 * (1.0 + std::abs(box.center[i]) + reach[i] + radius);
      fast.lo[i] = box.center[i] - reach[i] - radius - margin;
      fast.hi[i] = box.center[i] + reach[i] + radius + margin;
    }
    fastBoxes.push_back(fast);
  }
  buildGrid();
}

void CollisionChecker::Impl::buildGrid() {
  // About 4096 cells: for tens to hundreds of boxes a cell holds zero to a few of them, and
  // the grid stays small enough to sit in cache. A cell lists a box only when the box grown by
  // the radius may reach it (its AABB, then its own axes), so a thin rotated box is listed
  // along its length, not in its whole AABB. The lists together hold at most
  // kEntriesPerBox entries per box (at least kMinEntries): when the boxes would need more,
  // the grid is coarsened until they fit, so the checker's memory stays proportional to the
  // boxes whatever their shape (50,000 boxes across the whole world took 1.4 GB before).
  constexpr double kTargetCells = 4096.0;
  constexpr std::size_t kEntriesPerBox = 32;
  constexpr std::size_t kMinEntries = 65536;
  const std::size_t budget = std::max(kMinEntries, kEntriesPerBox * fastBoxes.size());
  double volume = 1.0;
  for (int i = 0; i < dimension; ++i) {
    volume *= world.upper[i] - world.lower[i];
  }
  std::vector<std::array<std::pair<int, int>, 3>> ranges(fastBoxes.size());
  for (double target = kTargetCells;; target /= 2.0) {
    const double side = std::pow(volume / target, 1.0 / dimension);
    for (int i = 0; i < 3; ++i) {
      cells[i] = 1;
      gridLower[i] = 0.0;
      inverseCell[i] = 0.0;
    }
    for (int i = 0; i < dimension; ++i) {
      const double extent = world.upper[i] - world.lower[i];
      cells[i] = std::clamp(static_cast<int>(std::ceil(extent / side)), 1, 1024);
      gridLower[i] = world.lower[i];
      inverseCell[i] = cells[i] / extent;
    }
    // Each box's AABB in cells (an empty range for boxes no in-bounds centre can reach: the
    // out-of-grid scan still finds them), and the number of cells those ranges cover.
    std::size_t covered = 0;
    for (std::size_t b = 0; b < fastBoxes.size(); ++b) {
      const FastBox& box = fastBoxes[b];
      std::size_t count = 1;
      for (int i = 0; i < 3; ++i) {
        ranges[b][i] = {0, 0};
      }
      for (int i = 0; i < dimension; ++i) {
        if (box.hi[i] < world.lower[i] || box.lo[i] > world.upper[i]) {
          count = 0;
          ranges[b][i] = {0, -1};
          break;
        }
        const double lo = std::floor((box.lo[i] - gridLower[i]) * inverseCell[i]);
        const double hi = std::floor((box.hi[i] - gridLower[i]) * inverseCell[i]);
        ranges[b][i] = {static_cast<int>(std::clamp(lo, 0.0, cells[i] - 1.0)),
                        static_cast<int>(std::clamp(hi, 0.0, cells[i] - 1.0))};
        count *= static_cast<std::size_t>(ranges[b][i].second - ranges[b][i].first + 1);
      }
      covered += count;
    }
    if (covered <= budget || (cells[0] == 1 && cells[1] == 1 && cells[2] == 1)) {
      break;
    }
  }

  std::array<double, 3> cellHalf{};
  for (int i = 0; i < dimension; ++i) {
    cellHalf[i] = 0.5 / inverseCell[i];
  }
  // False when the box grown by the radius is separated from cell (x, y, z) along one of the
  // box's own axes (the cell's axes are covered by the AABB range): then no centre in the
  // cell can touch it. Conservative: a cell it keeps may still be clear of the box.
  const auto mayReach = [&](const FastBox& box, int x, int y, int z) {
    const std::array<int, 3> index{x, y, z};
    std::array<double, 3> offset{};
    double scale = 1.0 + radius;
    for (int i = 0; i < dimension; ++i) {
      offset[i] = gridLower[i] + (index[i] + 0.5) / inverseCell[i] - box.center[i];
      scale += std::abs(box.center[i]) + box.half[i] + cellHalf[i];
    }
    const double margin = 1e-9 * scale;
    for (int k = 0; k < dimension; ++k) {
      double distance = 0.0;
      double reach = 0.0;
      for (int i = 0; i < dimension; ++i) {
        distance += box.axes[k][i] * offset[i];
        reach += std::abs(box.axes[k][i]) * cellHalf[i];
      }
      if (std::abs(distance) > box.half[k] + radius + reach + margin) {
        return false;
      }
    }
    return true;
  };
  const auto cellOf = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * cells[1] + y) * cells[0] + x;
  };
  const std::size_t total = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  // Two passes over the same cells: count per cell, then fill in box order, so the lists are
  // built in place (no list per cell growing by copies).
  cellStart.assign(total + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> next;
    if (pass == 1) {
      for (std::size_t c = 0; c < total; ++c) {
        cellStart[c + 1] += cellStart[c];
      }
      cellBoxes.assign(cellStart[total], 0);
      next.assign(cellStart.begin(), cellStart.end() - 1);
    }
    for (std::uint32_t b = 0; b < fastBoxes.size(); ++b) {
      const auto& range = ranges[b];
      for (int z = range[2].first; z <= range[2].second; ++z) {
        for (int y = range[1].first; y <= range[1].second; ++y) {
          for (int x = range[0].first; x <= range[0].second; ++x) {
            if (!mayReach(fastBoxes[b], x, y, z)) {
              continue;
            }
            const std::size_t cell = cellOf(x, y, z);
            if (pass == 0) {
              ++cellStart[cell + 1];
            } else {
              cellBoxes[next[cell]++] = b;
            }
          }
        }
      }
    }
  }
}

void CollisionChecker::Impl::buildFcl() {
  std::vector<fcl::CollisionObjectd*> raw;
  for (const Box& box : world.boxes) {
    auto geometry = std::make_shared<fcl::Boxd>(box.size);
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.linear() = box.rotation;
    pose.translation() = box.center;
    fclObjects.push_back(std::make_unique<fcl::CollisionObjectd>(geometry, pose));
    raw.push_back(fclObjects.back().get());
  }
  fclManager.registerObjects(raw);
  fclManager.setup();
}

template <int D>
bool CollisionChecker::Impl::fastTouches(const double* p) const {
  const double radiusSquared = radius * radius;
  std::size_t cell = 0;
  for (int i = D - 1; i >= 0; --i) {
    // The cell is floor(c); for c in [0, cells) that is the truncation, which is cheaper
    // (std::floor is a library call without SSE4.1), and floor(c) >= 0 exactly when c >= 0.
    const double c = (p[i] - gridLower[i]) * inverseCell[i];
    if (!(c >= 0.0 && c < cells[i])) {
      return std::any_of(fastBoxes.begin(), fastBoxes.end(), [&](const FastBox& box) {
        return sphereTouchesBox<D>(box, p, radiusSquared);
      });
    }
    cell = cell * cells[i] + static_cast<std::size_t>(c);
  }
  for (std::uint32_t k = cellStart[cell]; k < cellStart[cell + 1]; ++k) {
    if (sphereTouchesBox<D>(fastBoxes[cellBoxes[k]], p, radiusSquared)) {
      return true;
    }
  }
  return false;
}

template <int D>
void CollisionChecker::Impl::fastValidity(const double* positions, std::size_t stride, int count,
                                          const std::uint8_t* consider, std::uint8_t* valid) const {
  for (int k = 0; k < count; ++k) {
    double p[D];
    for (int i = 0; i < D; ++i) {
      p[i] = positions[i * stride + k];
    }
    valid[k] = consider[k] != 0 && centreInside(p) && !fastTouches<D>(p);
  }
}

bool CollisionChecker::Impl::fclTouches(const double* p) const {
  // The robot object lives on this call's stack, so concurrent queries share nothing mutable:
  // CollisionObject's constructor writes into its geometry (computeLocalAABB), and the
  // non-owning aliasing shared_ptr avoids an allocation per query.
  fcl::Sphered sphere(radius);
  const std::shared_ptr<fcl::CollisionGeometryd> geometry(std::shared_ptr<void>(), &sphere);
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = Eigen::Vector3d(p[0], p[1], dimension == 3 ? p[2] : 0.0);
  fcl::CollisionObjectd robot(geometry, pose);
  FclQuery query;
  fclManager.collide(&robot, &query, stopAtFirstContact);
  return query.hit;
}

CollisionChecker::CollisionChecker(World world)
    : CollisionChecker(std::move(world), CollisionBackend::Fast) {}

CollisionChecker::CollisionChecker(World world, CollisionBackend backend)
    : impl_(std::make_unique<Impl>(std::move(world), backend)) {}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&& other) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&& other) noexcept = default;

const World& CollisionChecker::world() const {
  return impl_->world;
}

int CollisionChecker::dimension() const {
  return impl_->dimension;
}

CollisionBackend CollisionChecker::backend() const {
  return impl_->backend;
}

bool CollisionChecker::inBounds(const double* position) const {
  return impl_->centreInside(position);
}

bool CollisionChecker::touchesObstacle(const double* position) const {
  if (impl_->backend == CollisionBackend::Fcl) {
    return impl_->fclTouches(position);
  }
  return impl_->dimension == 2 ? impl_->fastTouches<2>(position) : impl_->fastTouches<3>(position);
}

bool CollisionChecker::isValid(const double* position) const {
  impl_->checks.fetch_add(1, std::memory_order_relaxed);
  return inBounds(position) && !touchesObstacle(position);
}

void CollisionChecker::validity(const double* positions, std::size_t stride, int count,
                                const std::uint8_t* consider, std::uint8_t* valid) const {
  if (impl_->backend == CollisionBackend::Fast) {
    if (impl_->dimension == 2) {
      impl_->fastValidity<2>(positions, stride, count, consider, valid);
    } else {
      impl_->fastValidity<3>(positions, stride, count, consider, valid);
    }
    return;
  }
  for (int k = 0; k < count; ++k) {
    double p[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < impl_->dimension; ++i) {
      p[i] = positions[i * stride + k];
    }
    valid[k] = consider[k] != 0 && inBounds(p) && !impl_->fclTouches(p);
  }
}

bool CollisionChecker::boxIsFree(const double* lower, const double* upper) const {
  const Impl& impl = *impl_;
  if (impl.backend != CollisionBackend::Fast) {
    return false;
  }
  // Every p in the box is inside the bounds when both corners are (the test is per axis).
  if (!impl.centreInside(lower) || !impl.centreInside(upper)) {
    return false;
  }
  // The cell of p, floor((p - gridLower) * inverseCell) per axis, grows with p, so every p in
  // the box has its cell in the range of the corners' cells, and isValid tests p against the
  // boxes listed there (a p beyond the grid's last cell would be tested against every box:
  // no proof then). Each of them must be out of p's reach on some axis, which is the first
  // thing sphereTouchesBox tests: p[i] < lo[i] or p[i] > hi[i].
  constexpr std::size_t kMostCells = 64;
  std::array<int, 3> first{0, 0, 0};
  std::array<int, 3> last{0, 0, 0};
  std::size_t spanned = 1;
  for (int i = 0; i < impl.dimension; ++i) {
    const double lo = (lower[i] - impl.gridLower[i]) * impl.inverseCell[i];
    const double hi = (upper[i] - impl.gridLower[i]) * impl.inverseCell[i];
    if (!(lo >= 0.0 && hi < impl.cells[i])) {
      return false;
    }
    first[i] = static_cast<int>(lo);
    last[i] = static_cast<int>(hi);
    spanned *= static_cast<std::size_t>(last[i] - first[i] + 1);
  }
  if (spanned > kMostCells) {
    return false;
  }
  const int dimension = impl.dimension;
  for (int z = first[2]; z <= last[2]; ++z) {
    for (int y = first[1]; y <= last[1]; ++y) {
      for (int x = first[0]; x <= last[0]; ++x) {
        const std::size_t cell =
            (static_cast<std::size_t>(z) * impl.cells[1] + y) * impl.cells[0] + x;
        for (std::uint32_t k = impl.cellStart[cell]; k < impl.cellStart[cell + 1]; ++k) {
          const FastBox& box = impl.fastBoxes[impl.cellBoxes[k]];
          bool apart = false;
          for (int i = 0; i < dimension; ++i) {
            apart = apart || upper[i] < box.lo[i] || lower[i] > box.hi[i];
          }
          // Within the box's reach on every world axis (a rotated box's reach is loose): its
          // own axes may still keep the box apart, which sphereTouchesBox would find too.
          if (!apart && !(dimension == 2 ? apartAlongBoxAxes<2>(box, lower, upper, impl.radius)
                                         : apartAlongBoxAxes<3>(box, lower, upper, impl.radius))) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

void CollisionChecker::addChecks(std::uint64_t count) const {
  impl_->checks.fetch_add(count, std::memory_order_relaxed);
}

std::uint64_t CollisionChecker::checks() const {
  return impl_->checks.load(std::memory_order_relaxed);
}

}  // namespace btit::environments
