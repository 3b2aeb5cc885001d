// World families: worlds drawn at random from a distribution with one continuous parameter (a
// door width, a clutter density, a passage width), each exactly reproducible from (family,
// dimension, parameter, seed), so that planners are measured over many worlds rather than a
// few hand-built ones (environments/README.md, "World families").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "environments/World.h"

namespace btit::environments {

/// The random stream of one draw of a family: std::mt19937_64, whose output sequence the C++
/// standard fixes, with the distributions written here (the standard library's distributions
/// are implementation-defined: their values differ between libraries and versions).
class FamilyRandom {
 public:
  /// A stream seeded with seed (std::mt19937_64's own seeding, also fixed by the standard).
  explicit FamilyRandom(std::uint64_t seed);
  /// Uniform on [0, 1): the top 53 bits of one draw times 2^-53 (exact in a double).
  double unit();
  /// Uniform on [low, high), rounded to the micrometre (kFamilyQuantum) so that the written
  /// world reads back exactly and stays short.
  double uniform(double low, double high);
  /// Uniform on {0, ..., count - 1} (count >= 1), by rejection: no modulo bias.
  std::uint64_t below(std::uint64_t count);
  /// True with probability 1/2 (one draw).
  bool coin();

 private:
  std::mt19937_64 engine_;
};

/// Every generated coordinate is a multiple of this (1 micrometre), see FamilyRandom::uniform.
inline constexpr double kFamilyQuantum = 1e-6;

/// What a family's draw function fills in: an empty world of the dimension (bounds and robot
/// radius set, no boxes) to add the family's boxes to, and the start and goal positions its
/// rule places (dimension values each).
struct FamilyDraw {
  /// The world, bounds and robot radius given, boxes to add.
  World world;
  /// Start position, at which the robot is at rest.
  Eigen::VectorXd start;
  /// Goal position.
  Eigen::VectorXd goal;
};

/// A family's generator: one draw at parameter from the stream random (the only source of
/// randomness, so that a draw is the same on every machine). It may produce a world without a
/// path; generateFamilyWorld certifies each draw and discards those.
using FamilyDrawFunction = void (*)(FamilyRandom& random, double parameter, FamilyDraw& draw);

/// A family: its name, what its parameter is, the values the parameter may take, and its
/// generator. worldFamilies() holds one per family: adding a family is adding an entry there
/// (docs/EXTENDING.md, "A world family").
struct FamilyInfo {
  /// Name used by descriptors, trial records and `btit world` ("doors", "clutter", "passages").
  std::string name;
  /// The parameter, with its unit, e.g. "door width (m)".
  std::string parameter;
  /// Smallest and largest parameter value accepted in 2D (index 0) and in 3D (index 1).
  double lowest[2];
  /// See lowest.
  double highest[2];
  /// One line on what a world of the family holds.
  std::string summary;
  /// Draws one world (2D or 3D, as draw.world's dimension says).
  FamilyDrawFunction draw = nullptr;
  /// A few parameter values per dimension (2D, 3D), from the tightest to the widest, each with a
  /// certified world for the first seeds: the values the family's tests draw at.
  std::vector<double> examples[2];
};

/// One generated world: the world, the start and goal positions its rule places, and how many
/// draws before it were discarded for having no certified path (gridPathExists).
struct FamilyWorld {
  /// Family name.
  std::string family;
  /// 2 or 3.
  int dimension = 2;
  /// The family parameter it was drawn at.
  double parameter = 0.0;
  /// Its seed.
  std::uint64_t seed = 0;
  /// The world (bounds, robot radius, axis-aligned boxes).
  World world;
  /// Start position (dimension values), at which the robot is at rest.
  Eigen::VectorXd start;
  /// Goal position (dimension values).
  Eigen::VectorXd goal;
  /// Draws discarded before this one (no certified path from start to goal).
  int discarded = 0;
};

/// The families, in a stable order: the one table of them (names, ranges, generators).
const std::vector<FamilyInfo>& worldFamilies();

/// The family called name; throws InputError prefixed by where (the file and field, or the
/// option, that gave the name) and listing the families otherwise.
const FamilyInfo& findFamily(const std::string& name, const std::string& where);

/// Largest seed accepted (seeds are JSON integers in trial records: 2^32 - 1 keeps them plain).
inline constexpr std::uint64_t kMaxFamilySeed = 4294967295ULL;

/// Draws after which a (family, dimension, parameter, seed) with no certified world is an error.
inline constexpr int kMaxFamilyDraws = 100;

/// The world of (family, dimension, parameter, seed). Draw k = 0, 1, ... uses the stream seeded
/// by a hash of (family, dimension, seed, k) (not of the parameter: the worlds of one seed at
/// different parameter values share their random layout, which pairs them along the
/// parameter); the first draw whose start and goal are joined by a certified path
/// (gridPathExists at certificateResolution) is the world, the draws before it are counted in
/// `discarded`. Throws InputError prefixed by where (what gave the parameter) and naming the
/// family, the parameter and the seed for an unknown family, a dimension other than 2 or 3, a
/// parameter outside the family's range or not finite, a seed above kMaxFamilySeed, or
/// kMaxFamilyDraws draws without a path.
FamilyWorld generateFamilyWorld(const std::string& family, int dimension, double parameter,
                                std::uint64_t seed, const std::string& where);

/// Draw number `draw` of (family, dimension, parameter, seed) as the stream gives it, before any
/// check of its path (its `discarded` is draw): generateFamilyWorld returns the first of these
/// with a certified path. The inputs are checked as there.
FamilyWorld drawFamilyWorld(const std::string& family, int dimension, double parameter,
                            std::uint64_t seed, int draw, const std::string& where);

/// Spacing of the grid that certifies a path: 0.05 m in 2D, 0.1 m in 3D.
double certificateResolution(int dimension);

/// True when the grid of robot-centre positions lower + h i (per axis) holds a path from start
/// to goal that certifies a collision-free path of world's robot: neighbours differ by h along
/// one axis, and every point of the path (the start and goal joined to their nearest grid
/// points) is checked at spacing at most h against a robot whose radius is grown by h / 2, so
/// every point between two checked ones is at least the robot's radius from every obstacle and
/// inside the bounds. A path found is a path; a world whose only passages are within h of the
/// robot's diameter can be reported as having none. Start and goal have world.dimension values.
bool gridPathExists(const World& world, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                    double h);

/// A digest of a generated world (FNV-1a 64 over its world JSON text, start and goal), 16 hex
/// digits: equal digests mean the same world, on any machine.
std::string familyWorldDigest(const FamilyWorld& generated);

}  // namespace btit::environments
