// Fuzz target `problem`: the problem loader (algorithms/Problem.h, loadProblem) on arbitrary
// bytes. The input is written next to links to every file of environments/worlds/, so a
// relative "world" path reaches the repository's worlds as a problem file beside them does.
//
// Contract: loadProblem either throws btit::InputError or returns a problem whose system is
// valid, whose state bounds are finite with lower < upper, and whose start and goal have the
// system's dimension and lie within the bounds.
#include <cmath>
#include <filesystem>
#include <string>

#include "FuzzSupport.h"
#include "algorithms/Problem.h"
#include "common/Error.h"

namespace {

using btit::fuzz::violated;

std::string inputPath() {
  namespace fs = std::filesystem;
  const fs::path folder = btit::fuzz::scratch() / "worlds";
  fs::create_directories(folder);
  for (const auto& entry :
       fs::directory_iterator(fs::path(BTIT_SOURCE_DIR) / "environments" / "worlds")) {
    fs::create_symlink(entry.path(), folder / entry.path().filename());
  }
  return (folder / "input.problem.json").string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = inputPath();
  btit::fuzz::writeInput(path, data, size);
  btit::algorithms::Problem problem;
  try {
    problem = btit::algorithms::loadProblem(path);
  } catch (const btit::InputError&) {
    return 0;
  }
  try {
    problem.system.validate();
  } catch (const btit::InputError& error) {
    violated(std::string("a loaded problem's system is invalid: ") + error.what());
  }
  const auto& system = problem.system;
  const int n = system.stateDimension();
  if (problem.start.size() != n || problem.goal.size() != n) violated("start/goal length");
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(system.lower(i)) && std::isfinite(system.upper(i)) &&
          system.lower(i) < system.upper(i))) {
      violated("state bounds not finite with lower < upper");
    }
    for (const double x : {problem.start(i), problem.goal(i)}) {
      if (!(x >= system.lower(i) && x <= system.upper(i))) violated("start/goal out of bounds");
    }
  }
  return 0;
}
