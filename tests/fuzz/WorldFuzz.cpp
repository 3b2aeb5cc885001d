// Fuzz target `world`: the world loader (environments/World.h, loadWorld) on arbitrary bytes.
//
// Contract: the bytes, written to a file, either load or make loadWorld throw btit::InputError;
// a world that loads has dimension 2 or 3, finite bounds with lower < upper, a finite radius
// >= 0 and finite boxes of positive size, writes back (worldToJson) to JSON that loads as the
// same world, and gives a collision checker that answers a query.
#include <cmath>
#include <string>

#include "FuzzSupport.h"
#include "common/Error.h"
#include "environments/CollisionChecker.h"
#include "environments/World.h"

namespace {

using btit::environments::World;
using btit::fuzz::violated;

bool sameWorld(const World& a, const World& b) {
  if (a.name != b.name || a.dimension != b.dimension || a.lower != b.lower || a.upper != b.upper ||
      a.robotRadius != b.robotRadius || a.boxes.size() != b.boxes.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    if (a.boxes[i].center != b.boxes[i].center || a.boxes[i].size != b.boxes[i].size ||
        !a.boxes[i].rotation.isApprox(b.boxes[i].rotation, 1e-12)) {
      return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (btit::fuzz::scratch() / "input.world.json").string();
  btit::fuzz::writeInput(path, data, size);
  World world;
  try {
    world = btit::environments::loadWorld(path);
  } catch (const btit::InputError&) {
    return 0;
  }
  const int d = world.dimension;
  if (d != 2 && d != 3) violated("dimension " + std::to_string(d));
  if (world.lower.size() != d || world.upper.size() != d) violated("bounds of the wrong length");
  for (int i = 0; i < d; ++i) {
    if (!(std::isfinite(world.lower(i)) && std::isfinite(world.upper(i)) &&
          world.lower(i) < world.upper(i))) {
      violated("bounds not finite with lower < upper");
    }
  }
  if (!(std::isfinite(world.robotRadius) && world.robotRadius >= 0.0)) violated("radius");
  for (const auto& box : world.boxes) {
    if (!box.center.allFinite() || !box.rotation.allFinite() || !(box.size.minCoeff() > 0.0) ||
        !box.size.allFinite()) {
      violated("a box that is not finite with positive sizes");
    }
  }
  // The written form loads again as the same world.
  World again;
  try {
    again = btit::environments::parseWorld(btit::environments::worldToJson(world), "round trip");
  } catch (const btit::InputError& error) {
    violated(std::string("worldToJson does not load again: ") + error.what());
  }
  if (!sameWorld(world, again)) violated("worldToJson does not round-trip");
  // The checker builds on any loaded world and answers a query at the centre of the bounds.
  const btit::environments::CollisionChecker checker(world);
  const Eigen::VectorXd centre = (world.lower + world.upper) / 2.0;
  static_cast<void>(checker.isValid(centre.data()));
  return 0;
}
