#include "environments/World.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string_view>

#include "common/Error.h"
#include "common/JsonFile.h"

namespace btit::environments {

namespace {

using nlohmann::json;

/// Shortest text that reads back as the same double, so messages show values as written.
std::string formatNumber(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/// A JSON value as it would appear in the file.
std::string show(const json& value) {
  if (value.is_number_float()) {
    return formatNumber(value.get<double>());
  }
  return shown(value);
}

std::string joinField(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string indexField(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

/// Validating accessors that turn every problem into an InputError naming source and field.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& complaint) const {
    throw InputError(describeInput(source_, field, complaint));
  }

  void requireObject(const json& value, const std::string& field) const {
    if (!value.is_object()) {
      fail(field.empty() ? "(top level)" : field, "must be an object, got " + show(value));
    }
  }

  const json& member(const json& object, const std::string& parent, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) {
      fail(joinField(parent, key), "required field is missing");
    }
    return *it;
  }

  /// Unknown keys are rejected so that a typo ("obstacle", "radious") is not silently ignored.
  void rejectUnknownKeys(const json& object, const std::string& parent,
                         std::initializer_list<std::string_view> known) const {
    for (const auto& item : object.items()) {
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) {
        continue;
      }
      std::string list;
      for (const auto& name : known) {
        list += (list.empty() ? "" : ", ") + std::string(name);
      }
      fail(joinField(parent, item.key()), "unknown field (known fields: " + list + ")");
    }
  }

  double number(const json& value, const std::string& field) const {
    if (!value.is_number()) {
      fail(field, "must be a number, got " + show(value));
    }
    const double x = value.get<double>();
    if (!std::isfinite(x)) {
      fail(field, "must be finite, got " + formatNumber(x));
    }
    return x;
  }

  Eigen::VectorXd vector(const json& value, const std::string& field, int length,
                         const std::string& why) const {
    if (!value.is_array()) {
      fail(field, "must be an array of numbers, got " + show(value));
    }
    if (value.size() != static_cast<std::size_t>(length)) {
      fail(field, "must have " + std::to_string(length) + " entries (" + why + "), got " +
                      std::to_string(value.size()) + ": " + show(value));
    }
    Eigen::VectorXd result(length);
    for (int i = 0; i < length; ++i) {
      result[i] = number(value[i], indexField(field, i));
    }
    return result;
  }

 private:
  std::string source_;
};

Box parseBox(const Reader& reader, const json& entry, const std::string& field, int dimension) {
  reader.requireObject(entry, field);
  const json& type = reader.member(entry, field, "type");
  if (!type.is_string()) {
    reader.fail(joinField(field, "type"), "must be a string, got " + show(type));
  }
  if (type.get<std::string>() != "box") {
    reader.fail(joinField(field, "type"),
                "unknown obstacle type " + show(type) + " (known: \"box\")");
  }
  // Checked before unknown keys so that the message says what to use instead.
  if (dimension == 3 && entry.contains("yaw")) {
    reader.fail(joinField(field, "yaw"),
                "\"yaw\" is for 2D worlds, use \"rpy\" in 3D; got " + show(entry["yaw"]));
  }
  if (dimension == 2 && entry.contains("rpy")) {
    reader.fail(joinField(field, "rpy"),
                "\"rpy\" is for 3D worlds, use \"yaw\" in 2D; got " + show(entry["rpy"]));
  }
  if (dimension == 2) {
    reader.rejectUnknownKeys(entry, field, {"type", "center", "size", "yaw"});
  } else {
    reader.rejectUnknownKeys(entry, field, {"type", "center", "size", "rpy"});
  }

  const std::string dims = "dimension " + std::to_string(dimension);
  const std::string centerField = joinField(field, "center");
  const std::string sizeField = joinField(field, "size");
  const Eigen::VectorXd center =
      reader.vector(reader.member(entry, field, "center"), centerField, dimension, dims);
  const Eigen::VectorXd size =
      reader.vector(reader.member(entry, field, "size"), sizeField, dimension, dims);
  for (int i = 0; i < dimension; ++i) {
    if (size[i] <= 0.0) {
      reader.fail(indexField(sizeField, i), "must be positive, got " + formatNumber(size[i]));
    }
  }

  Box box;
  if (dimension == 2) {
    box.center = Eigen::Vector3d(center[0], center[1], 0.0);
    box.size = Eigen::Vector3d(size[0], size[1], kPlanarBoxHeight);
    if (entry.contains("yaw")) {
      box.rotation = rotationFromYaw(reader.number(entry["yaw"], joinField(field, "yaw")));
    }
  } else {
    box.center = center;
    box.size = size;
    if (entry.contains("rpy")) {
      const Eigen::VectorXd rpy =
          reader.vector(entry["rpy"], joinField(field, "rpy"), 3, "roll, pitch, yaw");
      box.rotation = rotationFromRpy(rpy[0], rpy[1], rpy[2]);
    }
  }
  return box;
}

}  // namespace

Eigen::Matrix3d rotationFromYaw(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

World parseWorld(const nlohmann::json& j, const std::string& source) {
  const Reader reader(source);
  reader.requireObject(j, "");
  reader.rejectUnknownKeys(j, "", {"name", "dimension", "bounds", "robot", "obstacles"});

  World world;
  const json& name = reader.member(j, "", "name");
  if (!name.is_string()) {
    reader.fail("name", "must be a string, got " + show(name));
  }
  world.name = name.get<std::string>();

  const json& dimension = reader.member(j, "", "dimension");
  if (!dimension.is_number_integer() ||
      (dimension.get<long long>() != 2 && dimension.get<long long>() != 3)) {
    reader.fail("dimension", "must be 2 or 3, got " + show(dimension));
  }
  world.dimension = dimension.get<int>();
  const std::string dims = "dimension " + std::to_string(world.dimension);

  const json& bounds = reader.member(j, "", "bounds");
  reader.requireObject(bounds, "bounds");
  reader.rejectUnknownKeys(bounds, "bounds", {"lower", "upper"});
  world.lower = reader.vector(reader.member(bounds, "bounds", "lower"), "bounds.lower",
                              world.dimension, dims);
  world.upper = reader.vector(reader.member(bounds, "bounds", "upper"), "bounds.upper",
                              world.dimension, dims);
  for (int i = 0; i < world.dimension; ++i) {
    if (!(world.upper[i] > world.lower[i])) {
      reader.fail(indexField("bounds.upper", i),
                  "must be greater than bounds.lower[" + std::to_string(i) + "] = " +
                      formatNumber(world.lower[i]) + ", got " + formatNumber(world.upper[i]));
    }
    // Samplers, measures and projections need a finite extent, not only finite ends.
    if (!std::isfinite(world.upper[i] - world.lower[i])) {
      reader.fail(indexField("bounds.upper", i), "the span from bounds.lower[" + std::to_string(i) +
                                                     "] = " + formatNumber(world.lower[i]) +
                                                     " is beyond double range, got " +
                                                     formatNumber(world.upper[i]));
    }
  }

  const json& robot = reader.member(j, "", "robot");
  reader.requireObject(robot, "robot");
  reader.rejectUnknownKeys(robot, "robot", {"radius"});
  world.robotRadius = reader.number(reader.member(robot, "robot", "radius"), "robot.radius");
  if (world.robotRadius < 0.0) {
    reader.fail("robot.radius", "must be non-negative, got " + formatNumber(world.robotRadius));
  }

  const json& obstacles = reader.member(j, "", "obstacles");
  if (!obstacles.is_array()) {
    reader.fail("obstacles", "must be an array, got " + show(obstacles));
  }
  if (obstacles.size() > kMaxObstacles) {
    reader.fail("obstacles", "holds " + std::to_string(obstacles.size()) +
                                 " obstacles, more than " + std::to_string(kMaxObstacles) +
                                 ", the most a world may hold");
  }
  world.boxes.reserve(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    world.boxes.push_back(
        parseBox(reader, obstacles[i], indexField("obstacles", i), world.dimension));
  }
  return world;
}

World loadWorld(const std::string& path) {
  const json j = readJsonFile(path, "cannot open file", "invalid JSON");
  return parseWorld(j, path);
}

nlohmann::json worldToJson(const World& w) {
  const auto firstEntries = [](const auto& v, int n) {
    json array = json::array();
    for (int i = 0; i < n; ++i) {
      array.push_back(v[i]);
    }
    return array;
  };
  json obstacles = json::array();
  for (const Box& box : w.boxes) {
    json entry = {{"type", "box"},
                  {"center", firstEntries(box.center, w.dimension)},
                  {"size", firstEntries(box.size, w.dimension)}};
    const Eigen::Matrix3d& r = box.rotation;
    if (r != Eigen::Matrix3d::Identity()) {
      const double yaw = std::atan2(r(1, 0), r(0, 0));
      if (w.dimension == 2) {
        entry["yaw"] = yaw;
      } else if (std::abs(r(2, 0)) < 1.0 - 1e-12) {
        entry["rpy"] = {std::atan2(r(2, 1), r(2, 2)), std::asin(-r(2, 0)), yaw};
      } else {
        // Gimbal lock (pitch = +-pi/2): only yaw - roll is defined; put it all in yaw.
        entry["rpy"] = {0.0, std::copysign(std::numbers::pi / 2, -r(2, 0)),
                        std::atan2(-r(0, 1), r(1, 1))};
      }
    }
    obstacles.push_back(entry);
  }
  return {{"name", w.name},
          {"dimension", w.dimension},
          {"bounds",
           {{"lower", firstEntries(w.lower, w.dimension)},
            {"upper", firstEntries(w.upper, w.dimension)}}},
          {"robot", {{"radius", w.robotRadius}}},
          {"obstacles", obstacles}};
}

}  // namespace btit::environments
