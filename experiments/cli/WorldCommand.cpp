// `btit world`: one world of a world family (environments/WorldFamilies.h) and its problem, so
// that any world of a family study can be looked at, rendered and planned on alone.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/Error.h"
#include "environments/WorldFamilies.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/runner/Families.h"

namespace btit::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kWorldUsage =
    "usage: btit world --family NAME --parameter X --seed S [--dimension 2|3] [--system NAME]\n"
    "                  -o FILE\n"
    "       btit world --list\n"
    "  Writes the world of (family, dimension, parameter, seed) to FILE and its problem\n"
    "  (start and goal at rest, placed by the family's rule) beside it, FILE with .json\n"
    "  replaced by .problem.json; the same arguments give the same bytes on any machine. The\n"
    "  system defaults to double_integrator_2d in 2D and linearized_quadrotor in 3D. Prints\n"
    "  one JSON line: the world's family, parameter, seed, dimension, the draws discarded\n"
    "  before it (no certified path), its digest and the two files. --list prints the\n"
    "  families and their parameter ranges. Exit status 0, or 2 on bad input.\n";

// FILE's problem file: FILE without its .json, with .problem.json.
std::string problemPathOf(const std::string& world) {
  const std::string suffix = ".json";
  std::string stem = world;
  if (stem.size() > suffix.size() &&
      stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0) {
    stem.resize(stem.size() - suffix.size());
  }
  return stem + ".problem.json";
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) {
    throw InputError(describeInput(path, "", "cannot write the file"));
  }
}

}  // namespace

int runWorld(const Args& args) {
  if (wantsHelp(args)) {
    std::cout << kWorldUsage;
    return 0;
  }
  const WorldOptions options = parseWorldOptions(args);
  if (options.list) {
    for (const environments::FamilyInfo& family : environments::worldFamilies()) {
      std::cout << family.name << ": " << family.parameter << " in [" << family.lowest[0] << ", "
                << family.highest[0] << "] (2D), [" << family.lowest[1] << ", " << family.highest[1]
                << "] (3D); " << family.summary << "\n";
    }
    return 0;
  }
  const runner::FamilySystem system =
      runner::resolveFamilySystem(json(options.system), "--system", "", ".");
  if (!system.builtin) {
    // Its problem would need state_bounds, which only the user can give: a family descriptor
    // takes them beside the system (experiments/README.md, "World families").
    throw InputError(describeInput(
        "--system", "",
        options.system + " is not a built-in system: btit world writes problems for built-in " +
            "systems (the world file is the same for any system of its dimension; a family " +
            "descriptor takes a system file or object with its state_bounds)"));
  }
  const int dimension = system.system.positionDimension;
  if (dimension != options.dimension) {
    throw InputError(describeInput("--system", "",
                                   options.system + " moves in " + std::to_string(dimension) +
                                       "D, the world is " + std::to_string(options.dimension) +
                                       "D (--dimension)"));
  }
  const std::string problemPath = problemPathOf(options.out);
  // Both files are checked writable before anything is drawn, and neither is left half-written.
  for (const std::string& path : {options.out, problemPath}) {
    const fs::path parent = fs::path(path).parent_path();
    std::error_code error;
    if (!parent.empty() && !fs::is_directory(parent, error)) {
      throw InputError(describeInput(
          path, "", "its directory does not exist" + (error ? " (" + error.message() + ")" : "")));
    }
  }
  const environments::FamilyWorld generated = environments::generateFamilyWorld(
      options.family, options.dimension, options.parameter, options.seed, "--parameter");
  json problem = runner::familyProblem(generated, json(options.system), "--system");
  problem["world"] = fs::path(options.out).filename().string();
  writeText(options.out, environments::worldToJson(generated.world).dump(1) + "\n");
  writeText(problemPath, problem.dump(1) + "\n");
  std::cout << json{{"family", generated.family},
                    {"parameter", generated.parameter},
                    {"seed", generated.seed},
                    {"dimension", generated.dimension},
                    {"discarded", generated.discarded},
                    {"digest", environments::familyWorldDigest(generated)},
                    {"world", options.out},
                    {"problem", problemPath}}
                   .dump()
            << "\n";
  return 0;
}

}  // namespace btit::cli
