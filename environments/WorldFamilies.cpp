#include "environments/WorldFamilies.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <queue>
#include <string_view>

#include "common/Error.h"
#include "common/Text.h"
#include "environments/CollisionChecker.h"
#include "environments/SyntheticWorlds.h"

namespace btit::environments {

FamilyRandom::FamilyRandom(std::uint64_t seed) : engine_(seed) {}

double FamilyRandom::unit() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double FamilyRandom::uniform(double low, double high) {
  return std::round((low + (high - low) * unit()) / kFamilyQuantum) * kFamilyQuantum;
}

std::uint64_t FamilyRandom::below(std::uint64_t count) {
  // The largest multiple of count that fits: draws at or above it would favour small values.
  const std::uint64_t limit = count * (UINT64_MAX / count);
  for (;;) {
    const std::uint64_t draw = engine_();
    if (draw < limit) {
      return draw % count;
    }
  }
}

bool FamilyRandom::coin() {
  return (engine_() >> 63) != 0;
}

namespace {

// Wall thickness of the generated worlds, as in the hand-built labs (environments/worlds/).
double wallThickness(int dimension) {
  return dimension == 2 ? 0.2 : 0.3;
}

// An axis-aligned box as its two corners (the z entries are unused in 2D).
struct Corners {
  double lo[3] = {0.0, 0.0, 0.0};
  double hi[3] = {0.0, 0.0, 0.0};
};

void addBox(World& world, const Corners& c) {
  Box box;
  for (int i = 0; i < world.dimension; ++i) {
    if (!(c.hi[i] - c.lo[i] > 1e-9)) {
      return;  // a piece of a pierced wall that the hole took whole
    }
    box.center[i] = 0.5 * (c.lo[i] + c.hi[i]);
    box.size[i] = c.hi[i] - c.lo[i];
  }
  if (world.dimension == 2) {
    box.center[2] = 0.0;
    box.size[2] = kPlanarBoxHeight;
  }
  world.boxes.push_back(box);
}

// The solid c minus the opening hole, which passes through c along `axis` (hole's entries on
// the other axes give the opening; its entries on `axis` are ignored): at most 2 boxes in 2D,
// 4 in 3D.
void addPierced(World& world, const Corners& c, int axis, const Corners& hole) {
  int others[2] = {-1, -1};
  int count = 0;
  for (int i = 0; i < world.dimension; ++i) {
    if (i != axis) {
      others[count++] = i;
    }
  }
  const int u = others[0];
  Corners piece = c;
  piece.hi[u] = hole.lo[u];
  addBox(world, piece);
  piece = c;
  piece.lo[u] = hole.hi[u];
  addBox(world, piece);
  if (count == 2) {
    const int v = others[1];
    piece = c;
    piece.lo[u] = hole.lo[u];
    piece.hi[u] = hole.hi[u];
    Corners lower = piece;
    lower.hi[v] = hole.lo[v];
    addBox(world, lower);
    Corners upper = piece;
    upper.lo[v] = hole.hi[v];
    addBox(world, upper);
  }
}

// Reflects coordinate `axis` of every box and of the given points through the middle of the
// bounds (exact up to one rounding, the same on every machine).
void mirror(World& world, int axis, std::initializer_list<Eigen::VectorXd*> points) {
  const double sum = world.lower[axis] + world.upper[axis];
  for (Box& box : world.boxes) {
    box.center[axis] = sum - box.center[axis];
  }
  for (Eigen::VectorXd* point : points) {
    (*point)[axis] = sum - (*point)[axis];
  }
}

// Distance test of a point against an axis-aligned box grown by margin: true when the point is
// closer than margin (squared distances; no square root, so exact everywhere).
bool within(const Corners& box, const Eigen::VectorXd& point, double margin, int dimension) {
  double squared = 0.0;
  for (int i = 0; i < dimension; ++i) {
    const double gap = std::max({0.0, box.lo[i] - point[i], point[i] - box.hi[i]});
    squared += gap * gap;
  }
  return squared < margin * margin;
}

// True when the boxes a and b, each grown by margin, overlap.
bool overlapping(const Corners& a, const Corners& b, double margin, int dimension) {
  for (int i = 0; i < dimension; ++i) {
    if (a.hi[i] + margin <= b.lo[i] || b.hi[i] + margin <= a.lo[i]) {
      return false;
    }
  }
  return true;
}

// A box of random sides in [smallest, largest] per axis lying inside the bounds.
Corners randomBox(FamilyRandom& random, const World& world, double smallest, double largest) {
  Corners box;
  for (int i = 0; i < world.dimension; ++i) {
    const double side = random.uniform(smallest, largest);
    const double low = random.uniform(world.lower[i], world.upper[i] - side);
    box.lo[i] = low;
    box.hi[i] = low + side;
  }
  return box;
}

using Draw = FamilyDraw;

// doors: a room around the start in the lower corner of the bounds and one around the goal in
// the opposite corner, each with one door of width w (2D: a gap in one of its two inner walls;
// 3D: a w x w opening in one of its two inner walls or its ceiling) at a random place, random
// islands between the rooms, start and goal at the rooms' centres; the whole mirrored in y at
// random. It generalises environments/worlds/enclosure_di_*.json.
void drawDoors(FamilyRandom& random, double w, Draw& draw) {
  World& world = draw.world;
  const int d = world.dimension;
  const double t = wallThickness(d);
  // Interior spans of a room per axis: x, y (and z).
  const double lowestSpan[3] = {d == 2 ? 2.4 : 3.0, d == 2 ? 2.0 : 2.5, 2.5};
  const double highestSpan[3] = {d == 2 ? 3.6 : 4.5, d == 2 ? 3.0 : 3.5, 3.5};
  Corners outer[2];
  for (int room = 0; room < 2; ++room) {
    double span[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < d; ++i) {
      span[i] = random.uniform(lowestSpan[i], highestSpan[i]);
    }
    // The room in the lower corner; the goal's is reflected into the upper corner below.
    World room0 = world;
    room0.boxes.clear();
    const int doorAxis = static_cast<int>(random.below(static_cast<std::uint64_t>(d)));
    Corners hole;
    for (int i = 0; i < d; ++i) {
      if (i != doorAxis) {
        hole.lo[i] = world.lower[i] + random.uniform(0.0, span[i] - w);
        hole.hi[i] = hole.lo[i] + w;
      }
    }
    for (int axis = 0; axis < d; ++axis) {
      // The wall (2D) or wall and ceiling (3D) on the inner side of this axis.
      Corners wall;
      for (int i = 0; i < d; ++i) {
        wall.lo[i] = world.lower[i];
        wall.hi[i] = world.lower[i] + span[i] + (i < axis ? t : 0.0);
      }
      wall.lo[axis] = world.lower[axis] + span[axis];
      wall.hi[axis] = wall.lo[axis] + t;
      if (axis == doorAxis) {
        addPierced(room0, wall, axis, hole);
      } else {
        addBox(room0, wall);
      }
    }
    Eigen::VectorXd centre(d);
    for (int i = 0; i < d; ++i) {
      centre[i] = world.lower[i] + 0.5 * span[i];
      outer[room].lo[i] = world.lower[i];
      outer[room].hi[i] = world.lower[i] + span[i] + t;
    }
    if (room == 1) {
      for (int i = 0; i < d; ++i) {
        mirror(room0, i, {&centre});
        const double sum = world.lower[i] + world.upper[i];
        const double lo = sum - outer[room].hi[i];
        outer[room].hi[i] = sum - outer[room].lo[i];
        outer[room].lo[i] = lo;
      }
    }
    world.boxes.insert(world.boxes.end(), room0.boxes.begin(), room0.boxes.end());
    (room == 0 ? draw.start : draw.goal) = centre;
  }
  // Islands keep 0.6 m (more than the robot's diameter) from the rooms' walls, so that they
  // never close a door from outside; an island without room after 200 tries is left out.
  const int islands = d == 2 ? 4 : 6;
  for (int k = 0; k < islands; ++k) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Corners island = randomBox(random, world, d == 2 ? 0.4 : 0.6, d == 2 ? 1.6 : 2.0);
      if (!overlapping(island, outer[0], 0.6, d) && !overlapping(island, outer[1], 0.6, d)) {
        addBox(world, island);
        break;
      }
    }
  }
  if (random.coin()) {
    mirror(world, 1, {&draw.start, &draw.goal});
  }
}

// clutter: start and goal fixed near opposite corners (1 m in from them in 2D, 1.5 m in 3D),
// boxes of random sides (0.3 to 1.5 m in 2D, 0.4 to 2 m in 3D) at random places added until
// their summed area (volume) reaches rho times the workspace's; overlaps count twice. A box
// closer than one robot diameter to the start or the goal is drawn again.
void drawClutter(FamilyRandom& random, double rho, Draw& draw) {
  World& world = draw.world;
  const int d = world.dimension;
  const double inset = d == 2 ? 1.0 : 1.5;
  draw.start = (world.lower.array() + inset).matrix();
  draw.goal = (world.upper.array() - inset).matrix();
  double measure = 1.0;
  for (int i = 0; i < d; ++i) {
    measure *= world.upper[i] - world.lower[i];
  }
  const double target = rho * measure;
  const double clearance = 2.0 * world.robotRadius;
  double covered = 0.0;
  while (covered < target && world.boxes.size() < 5000) {
    Corners box;
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      box = randomBox(random, world, d == 2 ? 0.3 : 0.4, d == 2 ? 1.5 : 2.0);
      placed = !within(box, draw.start, clearance, d) && !within(box, draw.goal, clearance, d);
    }
    if (!placed) {
      break;
    }
    double volume = 1.0;
    for (int i = 0; i < d; ++i) {
      volume *= box.hi[i] - box.lo[i];
    }
    covered += volume;
    addBox(world, box);
  }
}

// passages: three walls across x (2D: across the whole height; 3D: slabs across y and z), each
// 0.3 to 1.2 m thick at a random offset from the quarter points, each with one passage of width
// w (3D: a w x w square) at a random place; start and goal at mid-height 1 m (3D: 1.5 m) from
// the two ends.
void drawPassages(FamilyRandom& random, double w, Draw& draw) {
  World& world = draw.world;
  const int d = world.dimension;
  const double inset = d == 2 ? 1.0 : 1.5;
  draw.start = 0.5 * (world.lower + world.upper);
  draw.goal = draw.start;
  draw.start[0] = world.lower[0] + inset;
  draw.goal[0] = world.upper[0] - inset;
  const int walls = 3;
  const double jitter = d == 2 ? 0.6 : 0.8;
  const double length = world.upper[0] - world.lower[0];
  for (int k = 0; k < walls; ++k) {
    const double middle =
        world.lower[0] + length * (k + 1) / (walls + 1) + random.uniform(-jitter, jitter);
    const double thickness = random.uniform(0.3, 1.2);
    Corners wall;
    Corners hole;
    for (int i = 1; i < d; ++i) {
      wall.lo[i] = world.lower[i];
      wall.hi[i] = world.upper[i];
      hole.lo[i] = random.uniform(world.lower[i], world.upper[i] - w);
      hole.hi[i] = hole.lo[i] + w;
    }
    wall.lo[0] = middle - 0.5 * thickness;
    wall.hi[0] = middle + 0.5 * thickness;
    addPierced(world, wall, 0, hole);
  }
}

std::string formatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::uint64_t fnv1a(std::uint64_t hash, std::string_view bytes) {
  for (const char byte : bytes) {
    hash ^= static_cast<unsigned char>(byte);
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::uint64_t fnv1aInteger(std::uint64_t hash, std::uint64_t value) {
  // Little-endian bytes, whatever the machine's order.
  char bytes[8];
  for (int i = 0; i < 8; ++i) {
    bytes[i] = static_cast<char>((value >> (8 * i)) & 0xFF);
  }
  return fnv1a(hash, std::string_view(bytes, 8));
}

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;

// The seed of draw `draw` of (family, dimension, seed).
std::uint64_t drawSeed(const std::string& family, int dimension, std::uint64_t seed, int draw) {
  std::uint64_t hash = fnv1aInteger(kFnvOffset, family.size());
  hash = fnv1a(hash, family);
  hash = fnv1aInteger(hash, static_cast<std::uint64_t>(dimension));
  hash = fnv1aInteger(hash, seed);
  hash = fnv1aInteger(hash, static_cast<std::uint64_t>(draw));
  return splitMix64(hash);
}

}  // namespace

const std::vector<FamilyInfo>& worldFamilies() {
  static const std::vector<FamilyInfo> families = {
      {"doors",
       "door width (m)",
       {0.4, 0.5},
       {2.0, 2.5},
       "a room around the start and one around the goal, each with one door of this width "
       "(3D: a square opening), random islands between them",
       &drawDoors,
       {{0.6, 1.0, 2.0}, {0.8, 1.5, 2.5}}},
      {"clutter",
       "clutter density (summed obstacle area or volume over the workspace's)",
       {0.0, 0.0},
       {0.4, 0.4},
       "random axis-aligned boxes up to this density, start and goal near opposite corners",
       &drawClutter,
       {{0.0, 0.1, 0.2, 0.3}, {0.0, 0.1, 0.2, 0.3}}},
      {"passages",
       "passage width (m)",
       {0.4, 0.5},
       {4.0, 5.0},
       "three thick walls across the workspace, each with one passage of this width (3D: a "
       "square opening)",
       &drawPassages,
       {{0.6, 1.2, 4.0}, {0.8, 1.6, 5.0}}},
  };
  return families;
}

const FamilyInfo& findFamily(const std::string& name, const std::string& where) {
  std::vector<std::string> names;
  for (const FamilyInfo& family : worldFamilies()) {
    if (family.name == name) {
      return family;
    }
    names.push_back(family.name);
  }
  throw InputError(
      describeInput(where, "", "unknown family '" + name + "' (known: " + joined(names) + ")"));
}

double certificateResolution(int dimension) {
  return dimension == 2 ? 0.05 : 0.1;
}

namespace {

// The inputs of a draw, checked (generateFamilyWorld's contract).
void checkDraw(const std::string& family, int dimension, double parameter, std::uint64_t seed,
               const std::string& where) {
  const FamilyInfo& info = findFamily(family, where);
  if (dimension != 2 && dimension != 3) {
    throw InputError(
        describeInput(where, "", "the dimension must be 2 or 3, got " + std::to_string(dimension)));
  }
  const int index = dimension - 2;
  if (!std::isfinite(parameter) || parameter < info.lowest[index] ||
      parameter > info.highest[index]) {
    throw InputError(describeInput(where, "",
                                   family + " in " + std::to_string(dimension) + "D takes a " +
                                       info.parameter + " in [" + formatNumber(info.lowest[index]) +
                                       ", " + formatNumber(info.highest[index]) + "], got " +
                                       formatNumber(parameter)));
  }
  if (seed > kMaxFamilySeed) {
    throw InputError(describeInput(where, "",
                                   "the seed must be at most " + std::to_string(kMaxFamilySeed) +
                                       ", got " + std::to_string(seed)));
  }
}

FamilyWorld drawUnchecked(const std::string& family, int dimension, double parameter,
                          std::uint64_t seed, int k) {
  FamilyRandom random(drawSeed(family, dimension, seed, k));
  Draw draw;
  draw.world = emptyWorld(dimension);
  if (dimension == 3) {
    draw.world.robotRadius = 0.25;  // the quadrotor's, as in environments/worlds/lab_lq.json
  }
  draw.world.name = family + "_" + std::to_string(dimension) + "d_" + formatNumber(parameter) +
                    "_s" + std::to_string(seed);
  findFamily(family, "").draw(random, parameter, draw);
  FamilyWorld generated;
  generated.family = family;
  generated.dimension = dimension;
  generated.parameter = parameter;
  generated.seed = seed;
  generated.world = std::move(draw.world);
  generated.start = draw.start;
  generated.goal = draw.goal;
  generated.discarded = k;
  return generated;
}

}  // namespace

FamilyWorld drawFamilyWorld(const std::string& family, int dimension, double parameter,
                            std::uint64_t seed, int draw, const std::string& where) {
  checkDraw(family, dimension, parameter, seed, where);
  return drawUnchecked(family, dimension, parameter, seed, draw);
}

FamilyWorld generateFamilyWorld(const std::string& family, int dimension, double parameter,
                                std::uint64_t seed, const std::string& where) {
  checkDraw(family, dimension, parameter, seed, where);
  const double h = certificateResolution(dimension);
  for (int k = 0; k < kMaxFamilyDraws; ++k) {
    FamilyWorld generated = drawUnchecked(family, dimension, parameter, seed, k);
    if (gridPathExists(generated.world, generated.start, generated.goal, h)) {
      return generated;
    }
  }
  throw InputError(describeInput(
      where, "",
      family + " in " + std::to_string(dimension) + "D at " + formatNumber(parameter) + ", seed " +
          std::to_string(seed) + ": " + std::to_string(kMaxFamilyDraws) +
          " draws without a certified path from start to goal (grid of " + formatNumber(h) +
          " m); the parameter leaves too little room"));
}

bool gridPathExists(const World& world, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                    double h) {
  const int d = world.dimension;
  World grown = world;
  grown.robotRadius = world.robotRadius + 0.5 * h;
  const CollisionChecker checker(std::move(grown));
  long count[3] = {1, 1, 1};
  long stride[3] = {1, 1, 1};
  long total = 1;
  for (int i = 0; i < d; ++i) {
    count[i] = static_cast<long>(std::floor((world.upper[i] - world.lower[i]) / h)) + 1;
    stride[i] = total;
    total *= count[i];
  }
  // A grid point as its indices per axis; its position is lower + h i.
  using Point = std::array<long, 3>;
  const auto index = [&](const Point& p) {
    return p[0] * stride[0] + p[1] * stride[1] + p[2] * stride[2];
  };
  const auto valid = [&](const Point& p) {
    double position[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < d; ++i) {
      position[i] = world.lower[i] + h * static_cast<double>(p[i]);
    }
    return checker.isValid(position);
  };
  // The grid point nearest p, when both p and it are free (their distance is at most
  // h sqrt(3) / 2 < h, so the segment between them is covered).
  const auto entry = [&](const Eigen::VectorXd& p, Point& nearest) {
    nearest = {0, 0, 0};
    for (int i = 0; i < d; ++i) {
      nearest[i] = std::clamp(std::lround((p[i] - world.lower[i]) / h), 0L, count[i] - 1);
    }
    return checker.isValid(p.data()) && valid(nearest);
  };
  Point from;
  Point to;
  if (!entry(start, from) || !entry(goal, to)) {
    return false;
  }
  // A* over the grid (Manhattan distance in steps, consistent for unit steps): whether a path
  // exists does not depend on the order, and aiming at the goal visits far fewer of the 10^6
  // points of a 3D grid than a flood would. 0 unvisited, 1 free (queued once), 2 in collision.
  const auto estimate = [&](const Point& p) {
    return std::abs(p[0] - to[0]) + std::abs(p[1] - to[1]) + std::abs(p[2] - to[2]);
  };
  std::vector<unsigned char> state(static_cast<std::size_t>(total), 0);
  struct Open {
    long key;  // steps so far + estimate
    long steps;
    Point point;
    // Ties go to the point with more steps behind it (nearer the goal): in open space every
    // point of the box between start and goal has the same key, and this ends at the goal
    // instead of filling the box.
    bool operator>(const Open& other) const {
      return key > other.key || (key == other.key && steps < other.steps);
    }
  };
  std::priority_queue<Open, std::vector<Open>, std::greater<>> open;
  open.push({estimate(from), 0, from});
  state[static_cast<std::size_t>(index(from))] = 1;
  while (!open.empty()) {
    const Open current = open.top();
    open.pop();
    if (current.point == to) {
      return true;
    }
    for (int i = 0; i < d; ++i) {
      for (const long step : {-1L, 1L}) {
        Point next = current.point;
        next[i] += step;
        if (next[i] < 0 || next[i] >= count[i]) {
          continue;
        }
        unsigned char& seen = state[static_cast<std::size_t>(index(next))];
        if (seen != 0) {
          continue;
        }
        seen = valid(next) ? 1 : 2;
        if (seen == 1) {
          open.push({current.steps + 1 + estimate(next), current.steps + 1, next});
        }
      }
    }
  }
  return false;
}

std::string familyWorldDigest(const FamilyWorld& generated) {
  const auto listed = [](const Eigen::VectorXd& v) {
    nlohmann::json array = nlohmann::json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      array.push_back(v[i]);
    }
    return array.dump();
  };
  std::uint64_t hash = fnv1a(kFnvOffset, worldToJson(generated.world).dump());
  hash = fnv1a(hash, listed(generated.start));
  hash = fnv1a(hash, listed(generated.goal));
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace btit::environments
