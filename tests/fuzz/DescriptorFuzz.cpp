// Fuzz target `descriptor`: the experiment descriptor loader and resolver
// (experiments/runner/Descriptor.h), what `btit validate` runs: resolveDescriptor, then
// validateExperiment (the problem loaded, every planner configuration built in OMPL, nothing
// planned). The input is written to SCRATCH/experiments/fuzz/input.json beside a link
// SCRATCH/environments to the repository's environments/, so the descriptors' relative problem
// paths ("../../environments/worlds/lab_dir.problem.json") resolve as in experiments/.
//
// Contract: either btit::InputError, or an experiment with at least one configuration of
// unique labels, trials >= 1, a finite time > 0, whose resolved descriptor rebuilds
// (experimentFromResolved) into the same experiment.
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "FuzzSupport.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"

namespace {

using btit::fuzz::violated;

std::string inputPath() {
  namespace fs = std::filesystem;
  fs::create_symlink(fs::path(BTIT_SOURCE_DIR) / "environments",
                     btit::fuzz::scratch() / "environments");
  const fs::path folder = btit::fuzz::scratch() / "experiments" / "fuzz";
  fs::create_directories(folder);
  return (folder / "input.json").string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = inputPath();
  btit::fuzz::writeInput(path, data, size);
  btit::runner::Experiment experiment;
  try {
    experiment = btit::runner::resolveDescriptor(path);
    btit::runner::validateExperiment(experiment, path);
  } catch (const btit::InputError&) {
    return 0;
  }
  if (experiment.configs.empty()) violated("an experiment without planner configurations");
  std::set<std::string> labels;
  for (const auto& config : experiment.configs) {
    if (!labels.insert(config.label).second) violated("duplicate label " + config.label);
  }
  if (experiment.trials < 1) violated("trials < 1");
  if (!(std::isfinite(experiment.time) && experiment.time > 0.0)) violated("time not positive");
  btit::runner::Experiment again;
  try {
    again = btit::runner::experimentFromResolved(experiment.resolved, "round trip");
  } catch (const btit::InputError& error) {
    violated(std::string("the resolved descriptor does not load again: ") + error.what());
  }
  if (!btit::runner::sameExperiment(experiment.resolved, again.resolved)) {
    violated("the resolved descriptor does not rebuild into the same experiment");
  }
  return 0;
}
