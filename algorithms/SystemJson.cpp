#include "algorithms/SystemJson.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "common/Error.h"
#include "common/JsonFile.h"
#include "dynamics/GeneralSteering.h"

namespace btit::algorithms {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw InputError(describeInput(source, field, what));
}

double number(const json& value, const std::string& source, const std::string& field) {
  if (!value.is_number()) fail(source, field, "must be a number, got " + shown(value));
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(source, field, "must be finite, got " + shown(value));
  return x;
}

// A rows x cols matrix as a list of rows; rows < 0 or cols < 0 takes the file's count (which
// must then be at least 1).
Eigen::MatrixXd matrix(const json& value, const std::string& source, const std::string& field,
                       int rows, int cols, const std::string& shape) {
  if (!value.is_array() || value.empty() || !value.front().is_array()) {
    fail(source, field, "must be a matrix (a list of rows, " + shape + "), got " + shown(value));
  }
  if (rows < 0) rows = static_cast<int>(value.size());
  if (static_cast<int>(value.size()) != rows) {
    fail(source, field,
         "must have " + std::to_string(rows) + " rows (" + shape + "), got " +
             std::to_string(value.size()));
  }
  if (cols < 0) cols = static_cast<int>(value.front().size());
  if (cols < 1) fail(source, field + "[0]", "must not be empty");
  Eigen::MatrixXd out(rows, cols);
  for (int i = 0; i < rows; ++i) {
    const json& row = value[static_cast<std::size_t>(i)];
    const std::string rowField = field + "[" + std::to_string(i) + "]";
    if (!row.is_array() || static_cast<int>(row.size()) != cols) {
      fail(source, rowField,
           "must be a row of " + std::to_string(cols) + " numbers (" + shape + "), got " +
               shown(row));
    }
    for (int j = 0; j < cols; ++j) {
      out(i, j) = number(row[static_cast<std::size_t>(j)], source,
                         rowField + "[" + std::to_string(j) + "]");
    }
  }
  return out;
}

bool sameModel(const dynamics::LtiSystem& a, const dynamics::LtiSystem& b) {
  return a.A == b.A && a.B == b.B && a.c == b.c && a.R == b.R && a.stateNames == b.stateNames &&
         a.positionDimension == b.positionDimension;
}

}  // namespace

dynamics::LtiSystem parseSystemObject(const json& object, const std::string& source,
                                      const std::string& field) {
  const std::string prefix = field.empty() ? "" : field + ".";
  if (!object.is_object()) {
    fail(source, field,
         "must be a built-in name, a system file or a system object, got " + shown(object));
  }
  static const char* const kKeys[] = {"name", "description", "A",           "B",
                                      "c",    "R",           "state_names", "position_dimension"};
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const char* allowed : kKeys) known = known || key == allowed;
    if (!known) {
      fail(source, prefix + key,
           "unknown key (allowed: name, description, A, B, c, R, state_names, "
           "position_dimension)");
    }
  }
  for (const char* required : {"name", "A", "B", "R", "position_dimension"}) {
    if (!object.contains(required)) fail(source, prefix + required, "is missing");
  }
  dynamics::LtiSystem system;
  const json& name = object["name"];
  if (!name.is_string() || name.get<std::string>().empty()) {
    fail(source, prefix + "name", "must be a non-empty string, got " + shown(name));
  }
  system.name = name.get<std::string>();
  if (object.contains("description") && !object["description"].is_string()) {
    fail(source, prefix + "description", "must be a string, got " + shown(object["description"]));
  }
  system.A = matrix(object["A"], source, prefix + "A", -1, -1, "n x n");
  const int n = static_cast<int>(system.A.rows());
  if (system.A.cols() != n) {
    fail(source, prefix + "A",
         "must be square (n x n), got " + std::to_string(n) + " rows of " +
             std::to_string(system.A.cols()));
  }
  // The steering's fixed scratch holds this many states (and inputs: B has at most n useful
  // columns, and a bound keeps a hostile file from costing a huge singular value decomposition).
  constexpr int kMaxDimension = dynamics::GeneralSteering::kMaxStates;
  if (n > kMaxDimension) {
    fail(source, prefix + "A",
         "at most " + std::to_string(kMaxDimension) + " states, got " + std::to_string(n));
  }
  const std::string nText = std::to_string(n);
  system.B = matrix(object["B"], source, prefix + "B", n, -1, nText + " x m, n from A");
  const int m = static_cast<int>(system.B.cols());
  if (m > kMaxDimension) {
    fail(source, prefix + "B",
         "at most " + std::to_string(kMaxDimension) + " inputs, got " + std::to_string(m));
  }
  const std::string mText = std::to_string(m);
  system.R = matrix(object["R"], source, prefix + "R", m, m, mText + " x " + mText + ", m from B");
  system.c = Eigen::VectorXd::Zero(n);
  if (object.contains("c")) {
    const json& c = object["c"];
    if (!c.is_array() || static_cast<int>(c.size()) != n) {
      fail(source, prefix + "c", "must be a list of " + nText + " numbers, got " + shown(c));
    }
    for (int i = 0; i < n; ++i) {
      system.c(i) =
          number(c[static_cast<std::size_t>(i)], source, prefix + "c[" + std::to_string(i) + "]");
    }
  }
  if (object.contains("state_names")) {
    const json& names = object["state_names"];
    if (!names.is_array() || static_cast<int>(names.size()) != n) {
      fail(source, prefix + "state_names",
           "must be a list of " + nText + " names, got " + shown(names));
    }
    for (int i = 0; i < n; ++i) {
      const json& entry = names[static_cast<std::size_t>(i)];
      if (!entry.is_string() || entry.get<std::string>().empty()) {
        fail(source, prefix + "state_names[" + std::to_string(i) + "]",
             "must be a non-empty string, got " + shown(entry));
      }
      system.stateNames.push_back(entry.get<std::string>());
    }
  } else {
    for (int i = 0; i < n; ++i) system.stateNames.push_back("x" + std::to_string(i + 1));
  }
  const json& dimension = object["position_dimension"];
  if (!dimension.is_number_integer() || dimension.get<long long>() < 1 ||
      dimension.get<long long>() > n) {
    fail(source, prefix + "position_dimension",
         "must be an integer in [1, " + nText + "] (the first coordinates are the position), got " +
             shown(dimension));
  }
  system.positionDimension = dimension.get<int>();
  // No bounds of its own: a problem's world and state_bounds give them (steering ignores them).
  system.lower = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::max());
  system.upper = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::max());
  try {
    system.validate();
  } catch (const InputError& error) {
    fail(source, field, error.what());
  }
  if (const dynamics::SystemEntry* registered = dynamics::systems().lookup(system.name)) {
    if (!sameModel(system, registered->create())) {
      fail(source, prefix + "name",
           "'" + system.name +
               "' is a built-in model's name, but these are not its matrices: choose another name");
    }
  }
  return system;
}

dynamics::LtiSystem loadSystemFile(const std::string& path) {
  const json object = readJsonFile(path, "cannot open the system file", "malformed JSON");
  return parseSystemObject(object, path, "");
}

bool namesSystemFile(const std::string& text) {
  return text.size() > 5 && text.compare(text.size() - 5, 5, ".json") == 0;
}

ResolvedSystem resolveSystem(const json& field, const std::string& source,
                             const std::string& baseDirectory, const std::string& name) {
  ResolvedSystem resolved;
  if (field.is_object()) {
    resolved.system = parseSystemObject(field, source, name);
    return resolved;
  }
  if (!field.is_string()) {
    fail(source, name,
         "must be a built-in name, a system file (.json) or a system object, got " + shown(field));
  }
  const std::string text = field.get<std::string>();
  if (namesSystemFile(text)) {
    std::filesystem::path path = text;
    if (path.is_relative()) path = std::filesystem::path(baseDirectory) / path;
    // The overload with an error code: a name the file system refuses (longer than NAME_MAX,
    // found by the cli fuzz target) is an answer, not an exception.
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) {
      fail(source, name,
           "system file " + shown(field) + " not found (looked at " + path.string() +
               (error ? ": " + error.message() : "") + ")");
    }
    resolved.system = loadSystemFile(path.string());
    return resolved;
  }
  try {
    resolved.system = dynamics::makeSystem(text);
  } catch (const InputError& error) {
    fail(source, name,
         std::string(error.what()) + "; or give a system file (.json) or a system object");
  }
  resolved.builtin = true;
  return resolved;
}

json systemToJson(const dynamics::LtiSystem& system) {
  const auto rows = [](const Eigen::MatrixXd& m) {
    json out = json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
      out.push_back(row);
    }
    return out;
  };
  json object;
  object["name"] = system.name;
  object["A"] = rows(system.A);
  object["B"] = rows(system.B);
  object["c"] = std::vector<double>(system.c.data(), system.c.data() + system.c.size());
  object["R"] = rows(system.R);
  object["state_names"] = system.stateNames;
  object["position_dimension"] = system.positionDimension;
  return object;
}

}  // namespace btit::algorithms
