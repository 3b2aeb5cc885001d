// The World JSON contract of docs/ARCHITECTURE.md: loading, round trip, and one test per kind of
// bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "common/Error.h"
#include "environments/World.h"

namespace btit::environments {
namespace {

using nlohmann::json;

const std::string kDataDir = std::string(BTIT_SOURCE_DIR) + "/tests/environments/data/";

json validWorld2d() {
  return json::parse(R"({
    "name": "lab", "dimension": 2,
    "bounds": {"lower": [0, 0], "upper": [14, 8]},
    "robot": {"radius": 0.2},
    "obstacles": [
      {"type": "box", "center": [7.0, 4.0], "size": [0.3, 5.0]},
      {"type": "box", "center": [3.0, 6.0], "size": [2.0, 0.3], "yaw": 0.4}
    ]})");
}

json validWorld3d() {
  return json::parse(R"({
    "name": "lab3", "dimension": 3,
    "bounds": {"lower": [0, 0, 0], "upper": [18, 10, 8]},
    "robot": {"radius": 0.3},
    "obstacles": [
      {"type": "box", "center": [9.0, 5.0, 4.0], "size": [0.3, 6.0, 8.0]},
      {"type": "box", "center": [4.0, 2.0, 3.0], "size": [2.0, 1.0, 0.5], "rpy": [0.1, -0.2, 0.3]}
    ]})");
}

/// The message parseWorld gives for j (source "lab.json"), or "no error".
std::string parseError(const json& j) {
  try {
    parseWorld(j, "lab.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string loadError(const std::string& path) {
  try {
    loadWorld(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void expectSameWorld(const World& a, const World& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.dimension, b.dimension);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.robotRadius, b.robotRadius);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].center, b.boxes[i].center) << "box " << i;
    EXPECT_EQ(a.boxes[i].size, b.boxes[i].size) << "box " << i;
    EXPECT_TRUE(a.boxes[i].rotation.isApprox(b.boxes[i].rotation, 1e-12)) << "box " << i;
  }
}

TEST(WorldLoad, ReadsTheDesignExample) {
  const World w = loadWorld(kDataDir + "lab_2d.json");
  EXPECT_EQ(w.name, "lab_2d");
  EXPECT_EQ(w.dimension, 2);
  EXPECT_EQ(w.lower, Eigen::Vector2d(0, 0));
  EXPECT_EQ(w.upper, Eigen::Vector2d(14, 8));
  EXPECT_EQ(w.robotRadius, 0.2);
  ASSERT_EQ(w.boxes.size(), 2u);
  EXPECT_EQ(w.boxes[0].center, Eigen::Vector3d(7.0, 4.0, 0.0));
  EXPECT_EQ(w.boxes[0].size, Eigen::Vector3d(0.3, 5.0, kPlanarBoxHeight));
  EXPECT_EQ(w.boxes[0].rotation, Eigen::Matrix3d::Identity());
  EXPECT_TRUE(w.boxes[1].rotation.isApprox(rotationFromYaw(0.4)));
}

TEST(WorldLoad, Reads3dWithRpy) {
  const World w = loadWorld(kDataDir + "lab_3d.json");
  EXPECT_EQ(w.dimension, 3);
  ASSERT_EQ(w.boxes.size(), 2u);
  EXPECT_EQ(w.boxes[1].size, Eigen::Vector3d(2.0, 1.0, 0.5));
  EXPECT_TRUE(w.boxes[1].rotation.isApprox(rotationFromRpy(0.1, -0.2, 0.3)));
}

TEST(WorldRotation, YawTurnsXTowardsY) {
  const Eigen::Vector3d x = rotationFromYaw(std::numbers::pi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(x.isApprox(Eigen::Vector3d::UnitY()));
}

TEST(WorldRotation, RpyIsRzRyRx) {
  const double roll = 0.3, pitch = -0.7, yaw = 1.1;
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll);
  ry << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  EXPECT_TRUE(rotationFromRpy(roll, pitch, yaw).isApprox(rz * ry * rx, 1e-14));
}

TEST(WorldRoundTrip, TwoDimensional) {
  const World w = parseWorld(validWorld2d(), "lab.json");
  expectSameWorld(w, parseWorld(worldToJson(w), "round-trip"));
}

TEST(WorldRoundTrip, ThreeDimensional) {
  const World w = parseWorld(validWorld3d(), "lab.json");
  expectSameWorld(w, parseWorld(worldToJson(w), "round-trip"));
}

TEST(WorldRoundTrip, ThroughTextAndGimbalLock) {
  json j = validWorld3d();
  j["obstacles"].push_back({{"type", "box"},
                            {"center", {1, 1, 1}},
                            {"size", {1, 2, 3}},
                            {"rpy", {0.4, std::numbers::pi / 2, -0.5}}});
  j["obstacles"].push_back({{"type", "box"},
                            {"center", {2, 2, 2}},
                            {"size", {1, 2, 3}},
                            {"rpy", {0.4, -std::numbers::pi / 2, -0.5}}});
  const World w = parseWorld(j, "lab.json");
  expectSameWorld(w, parseWorld(json::parse(worldToJson(w).dump()), "round-trip"));
}

TEST(WorldRoundTrip, AxisAlignedBoxesGetNoRotationField) {
  const json out = worldToJson(parseWorld(validWorld2d(), "lab.json"));
  EXPECT_FALSE(out["obstacles"][0].contains("yaw"));
  EXPECT_TRUE(out["obstacles"][1].contains("yaw"));
}

TEST(WorldLoad, EveryShippedWorldLoads) {
  const std::filesystem::path dir =
      std::filesystem::path(BTIT_SOURCE_DIR) / "environments" / "worlds";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::size_t worlds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    // Problem descriptors (*.problem.json) live beside the worlds and are not worlds.
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file.ends_with(".problem.json")) {
      continue;
    }
    EXPECT_NO_THROW(loadWorld(entry.path().string())) << entry.path();
    ++worlds;
  }
  // empty_2d, empty_3d, wall_gap_2d, wall_gap_3d, lab_dir, lab_lq: finding fewer means the
  // listing went wrong, not that every world loads.
  EXPECT_GE(worlds, 6u);
}

TEST(WorldErrors, FileNotFound) {
  EXPECT_EQ(loadError(kDataDir + "no_such_world.json"),
            kDataDir + "no_such_world.json: cannot open file: No such file or directory");
}

TEST(WorldErrors, MalformedJsonGivesParserPosition) {
  const std::string message = loadError(kDataDir + "malformed.json");
  EXPECT_EQ(
      message.rfind(kDataDir + "malformed.json: invalid JSON: parse error at line 4, column", 0),
      0u)
      << message;
}

TEST(WorldErrors, NumberOverflowInFileNamesTheFile) {
  const std::string message = loadError(kDataDir + "overflow.json");
  EXPECT_EQ(message.rfind(kDataDir + "overflow.json: invalid JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("1e400"), std::string::npos) << message;
}

TEST(WorldErrors, BadFieldInFileNamesFileFieldAndValue) {
  EXPECT_EQ(loadError(kDataDir + "negative_size.json"),
            kDataDir + "negative_size.json: obstacles[2].size[1]: must be positive, got -0.3");
}

TEST(WorldErrors, TopLevelNotAnObject) {
  EXPECT_EQ(parseError(json::array()), "lab.json: (top level): must be an object, got []");
}

TEST(WorldErrors, MissingTopLevelField) {
  for (const char* key : {"name", "dimension", "bounds", "robot", "obstacles"}) {
    json j = validWorld2d();
    j.erase(key);
    EXPECT_EQ(parseError(j), std::string("lab.json: ") + key + ": required field is missing");
  }
}

TEST(WorldErrors, MissingNestedField) {
  json j = validWorld2d();
  j["bounds"].erase("upper");
  EXPECT_EQ(parseError(j), "lab.json: bounds.upper: required field is missing");
  j = validWorld2d();
  j["robot"].erase("radius");
  EXPECT_EQ(parseError(j), "lab.json: robot.radius: required field is missing");
  j = validWorld2d();
  j["obstacles"][1].erase("size");
  EXPECT_EQ(parseError(j), "lab.json: obstacles[1].size: required field is missing");
  j = validWorld2d();
  j["obstacles"][0].erase("type");
  EXPECT_EQ(parseError(j), "lab.json: obstacles[0].type: required field is missing");
}

TEST(WorldErrors, WrongType) {
  json j = validWorld2d();
  j["robot"]["radius"] = "big";
  EXPECT_EQ(parseError(j), "lab.json: robot.radius: must be a number, got \"big\"");
  j = validWorld2d();
  j["name"] = 3;
  EXPECT_EQ(parseError(j), "lab.json: name: must be a string, got 3");
  j = validWorld2d();
  j["obstacles"] = json::object();
  EXPECT_EQ(parseError(j), "lab.json: obstacles: must be an array, got {}");
  j = validWorld2d();
  j["obstacles"][1]["center"][0] = "x";
  EXPECT_EQ(parseError(j), "lab.json: obstacles[1].center[0]: must be a number, got \"x\"");
  j = validWorld2d();
  j["bounds"]["lower"] = 0;
  EXPECT_EQ(parseError(j), "lab.json: bounds.lower: must be an array of numbers, got 0");
  j = validWorld2d();
  j["robot"] = 0.2;
  EXPECT_EQ(parseError(j), "lab.json: robot: must be an object, got 0.2");
  j = validWorld2d();
  j["obstacles"][0]["type"] = 1;
  EXPECT_EQ(parseError(j), "lab.json: obstacles[0].type: must be a string, got 1");
}

TEST(WorldErrors, WrongArrayLengthForDimension) {
  json j = validWorld2d();
  j["obstacles"][0]["center"] = {7.0, 4.0, 1.0};
  EXPECT_EQ(
      parseError(j),
      "lab.json: obstacles[0].center: must have 2 entries (dimension 2), got 3: [7.0,4.0,1.0]");
  j = validWorld3d();
  j["bounds"]["upper"] = {18, 10};
  EXPECT_EQ(parseError(j),
            "lab.json: bounds.upper: must have 3 entries (dimension 3), got 2: [18,10]");
  j = validWorld3d();
  j["obstacles"][1]["rpy"] = {0.1, 0.2};
  EXPECT_EQ(parseError(j),
            "lab.json: obstacles[1].rpy: must have 3 entries (roll, pitch, yaw), got 2: [0.1,0.2]");
}

TEST(WorldErrors, DimensionNotTwoOrThree) {
  json j = validWorld2d();
  j["dimension"] = 4;
  EXPECT_EQ(parseError(j), "lab.json: dimension: must be 2 or 3, got 4");
  j["dimension"] = 2.5;
  EXPECT_EQ(parseError(j), "lab.json: dimension: must be 2 or 3, got 2.5");
  j["dimension"] = "2";
  EXPECT_EQ(parseError(j), "lab.json: dimension: must be 2 or 3, got \"2\"");
}

TEST(WorldErrors, NegativeOrZeroSize) {
  json j = validWorld2d();
  j["obstacles"][1]["size"][1] = -0.3;
  EXPECT_EQ(parseError(j), "lab.json: obstacles[1].size[1]: must be positive, got -0.3");
  j["obstacles"][1]["size"][1] = 0.0;
  EXPECT_EQ(parseError(j), "lab.json: obstacles[1].size[1]: must be positive, got 0");
}

TEST(WorldErrors, LowerNotBelowUpper) {
  json j = validWorld2d();
  j["bounds"]["upper"][1] = 0;
  EXPECT_EQ(parseError(j),
            "lab.json: bounds.upper[1]: must be greater than bounds.lower[1] = 0, got 0");
  j["bounds"]["upper"][1] = -2.5;
  EXPECT_EQ(parseError(j),
            "lab.json: bounds.upper[1]: must be greater than bounds.lower[1] = 0, got -2.5");
}

TEST(WorldErrors, NegativeRadius) {
  json j = validWorld2d();
  j["robot"]["radius"] = -0.1;
  EXPECT_EQ(parseError(j), "lab.json: robot.radius: must be non-negative, got -0.1");
}

TEST(WorldErrors, ZeroRadiusIsAPointRobot) {
  json j = validWorld2d();
  j["robot"]["radius"] = 0;
  EXPECT_EQ(parseWorld(j, "lab.json").robotRadius, 0.0);
}

TEST(WorldErrors, UnknownObstacleType) {
  json j = validWorld2d();
  j["obstacles"][1]["type"] = "sphere";
  EXPECT_EQ(parseError(j),
            "lab.json: obstacles[1].type: unknown obstacle type \"sphere\" (known: \"box\")");
}

TEST(WorldErrors, NonFiniteNumbers) {
  const double inf = std::numeric_limits<double>::infinity();
  json j = validWorld2d();
  j["obstacles"][0]["center"][1] = inf;
  EXPECT_EQ(parseError(j), "lab.json: obstacles[0].center[1]: must be finite, got inf");
  j = validWorld2d();
  j["bounds"]["lower"][0] = -inf;
  EXPECT_EQ(parseError(j), "lab.json: bounds.lower[0]: must be finite, got -inf");
  j = validWorld2d();
  j["obstacles"][1]["yaw"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(parseError(j), "lab.json: obstacles[1].yaw: must be finite, got nan");
  j = validWorld2d();
  j["robot"]["radius"] = inf;
  EXPECT_EQ(parseError(j), "lab.json: robot.radius: must be finite, got inf");
}

TEST(WorldErrors, YawIn3dAndRpyIn2d) {
  json j = validWorld3d();
  j["obstacles"][0]["yaw"] = 0.4;
  EXPECT_EQ(parseError(j),
            "lab.json: obstacles[0].yaw: \"yaw\" is for 2D worlds, use \"rpy\" in 3D; got 0.4");
  j = validWorld2d();
  j["obstacles"][0]["rpy"] = {0, 0, 0.4};
  EXPECT_EQ(
      parseError(j),
      "lab.json: obstacles[0].rpy: \"rpy\" is for 3D worlds, use \"yaw\" in 2D; got [0,0,0.4]");
}

TEST(WorldErrors, UnknownTopLevelKey) {
  json j = validWorld2d();
  j["obstacle"] = json::array();
  EXPECT_EQ(parseError(j),
            "lab.json: obstacle: unknown field (known fields: name, dimension, bounds, robot, "
            "obstacles)");
}

TEST(WorldErrors, UnknownNestedKey) {
  json j = validWorld2d();
  j["robot"]["radious"] = 0.2;
  EXPECT_EQ(parseError(j), "lab.json: robot.radious: unknown field (known fields: radius)");
  j = validWorld2d();
  j["obstacles"][0]["colour"] = "red";
  EXPECT_EQ(parseError(j),
            "lab.json: obstacles[0].colour: unknown field (known fields: type, center, size, yaw)");
}

}  // namespace
}  // namespace btit::environments
