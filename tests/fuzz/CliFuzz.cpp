// Fuzz target `cli`: the command-line parsers of `btit` (experiments/cli/Options.h), never a
// run. The input is an argument list, one argument per line: the first line names the
// subcommand (steer, plan, run, validate, merge, export-ompl), the rest are its arguments.
//
// Contract: the subcommand's parser either throws btit::InputError or returns options within
// their documented ranges (each option's --help and the checks in Options.cpp).
#include <cmath>
#include <string>
#include <vector>

#include "FuzzSupport.h"
#include "algorithms/PlannerRegistry.h"
#include "common/Error.h"
#include "experiments/cli/Options.h"

namespace {

using btit::fuzz::violated;
namespace cli = btit::cli;

void checkSteer(const cli::Args& args) {
  const cli::SteerOptions options = cli::parseSteerOptions(args);
  if (options.help) return;
  const int n = options.system.stateDimension();
  if (options.from.size() != n || options.to.size() != n) violated("steer: state length");
  if (!options.from.allFinite() || !options.to.allFinite()) violated("steer: non-finite state");
  if (options.at && !std::isfinite(*options.at)) violated("steer: non-finite --at");
}

void checkPlan(const cli::Args& args) {
  const cli::PlanOptions options = cli::parsePlanOptions(args);
  btit::algorithms::findPlanner(options.planner);
  if (!(options.timeLimit > 0.0 && options.timeLimit <= cli::kMaxTimeLimit)) {
    violated("plan: --time out of range");
  }
  if (options.seed && *options.seed < 1) violated("plan: --seed 0");
  if (options.statesPerEdge < 1) violated("plan: --states-per-edge < 1");
  for (const auto& share : {options.fullShare, options.restFraction}) {
    if (share && !(*share > 0.0 && *share <= 1.0)) violated("plan: a sampler share outside (0, 1]");
  }
  if (!(std::isfinite(options.distanceWeight) && options.distanceWeight > 0.0)) {
    violated("plan: --distance-weight not positive");
  }
  if (options.problemPath.empty() && !options.listParams) violated("plan: no problem");
  for (const auto& [name, value] : options.params) {
    if (name.empty()) violated("plan: --set with an empty name");
  }
}

void checkExperiment(const cli::Args& args, bool running) {
  const cli::ExperimentArgs parsed = cli::parseExperimentArgs(args, running);
  if (parsed.descriptor.empty()) violated("no descriptor");
  if (parsed.overrides.trials && *parsed.overrides.trials < 1) violated("--trials < 1");
  if (parsed.overrides.time &&
      !(std::isfinite(*parsed.overrides.time) && *parsed.overrides.time > 0.0)) {
    violated("--time not positive");
  }
  if (running) {
    if (parsed.run.out.empty()) violated("run: no --out");
    if (parsed.run.jobs < 1) violated("run: --jobs < 1");
    const auto& shard = parsed.run.shard;
    if (!(shard.count >= 1 && shard.index >= 1 && shard.index <= shard.count)) {
      violated("run: --shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count));
    }
    if (parsed.progress != "auto" && parsed.progress != "bar" && parsed.progress != "lines") {
      violated("run: --progress " + parsed.progress);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cli::Args args;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    args.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  const std::string command = args.front();
  args.erase(args.begin());
  try {
    if (command == "steer") {
      checkSteer(args);
    } else if (command == "plan") {
      checkPlan(args);
    } else if (command == "run" || command == "validate") {
      checkExperiment(args, command == "run");
    } else if (command == "merge") {
      const cli::MergeArgs parsed = cli::parseMergeArgs(args);
      if (parsed.directories.empty() || parsed.out.empty()) violated("merge: empty arguments");
    } else if (command == "export-ompl") {
      const cli::ExportArgs parsed = cli::parseExportArgs(args);
      if (parsed.directory.empty() || parsed.out.empty()) violated("export-ompl: empty arguments");
    }
  } catch (const btit::InputError&) {
  }
  return 0;
}
