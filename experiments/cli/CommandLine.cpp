// btit's command line as a function: the `btit` program is main.cpp over it, and a program that
// extends btit (examples/custom_policy) registers its components and calls it.
#include "experiments/cli/CommandLine.h"

#include <sys/resource.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <map>
#include <string>

#include "common/Error.h"
#include "experiments/cli/Commands.h"
#include "experiments/runner/Version.h"

namespace {

struct Command {
  std::function<int(const btit::cli::Args&)> run;
  const char* summary;
};

const std::map<std::string, Command>& commands() {
  static const std::map<std::string, Command> table = {
      {"list",
       {btit::cli::runList,
        "list [planners|termination|sampling|connection|systems] [--markdown|--json]   registered "
        "components"}},
      {"export-ompl",
       {btit::cli::runExportOmpl,
        "export-ompl DIR -o results.log   results as an OMPL benchmark log (Planner Arena)"}},
      {"merge",
       {btit::cli::runMerge,
        "merge DIR... --out OUT [--allow-mixed]   join results directories (shards)"}},
      {"plan",
       {btit::cli::runPlan,
        "plan PROBLEM.json --planner NAME [--time S] [--seed N] [--out FILE]   plan (see plan "
        "--help)"}},
      {"run",
       {btit::cli::runRun,
        "run DESCRIPTOR.json --out DIR [--jobs N] [--trials K] [--time S] [--shard I/N]   run an "
        "experiment"}},
      {"status",
       {btit::cli::runStatus,
        "status DIR... [--shard I/N]   trials recorded and missing per configuration and shard"}},
      {"steer",
       {btit::cli::runSteer,
        "steer --system NAME --from X0 --to X1 [--at T]   optimal steering as JSON"}},
      {"view",
       {btit::cli::runView,
        "view RECORDING... -o PAGE.html   replay recordings of plan --record in a web page"}},
      {"validate",
       {btit::cli::runValidate,
        "validate DESCRIPTOR.json   check a descriptor, print it resolved"}},
      {"world",
       {btit::cli::runWorld,
        "world --family NAME --parameter X --seed S -o FILE   one world of a world family"}},
  };
  return table;
}

void printUsage(std::ostream& out) {
  out << "usage: btit COMMAND [ARGS]\n       btit --version\n\ncommands:\n";
  for (const auto& [name, command] : commands()) out << "  " << command.summary << "\n";
}

}  // namespace

int btit::cli::main(int argc, char** argv) {
  if (argc < 2) {
    printUsage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    printUsage(std::cout);
    return 0;
  }
  if (name == "--version" || name == "version") {
    // The string trial records carry: the project version and the build's git description.
    if (argc > 2) {
      std::cerr << "btit --version: error: takes no arguments, got '" << argv[2] << "'\n";
      return 2;
    }
    std::cout << "btit " << btit::runner::versionString() << "\n";
    return 0;
  }
  const auto found = commands().find(name);
  if (found == commands().end()) {
    std::cerr << "btit: unknown command '" << name << "'\n";
    printUsage(std::cerr);
    return 2;
  }
  btit::cli::Args args(argv + 2, argv + argc);
  try {
    return found->second.run(args);
  } catch (const btit::InputError& error) {
    std::cerr << "btit " << name << ": error: " << error.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    // The environment's limit (ulimit -v, the machine's memory), not a fault of btit's.
    struct rlimit limit {};
    std::cerr << "btit " << name << ": error: out of memory";
    if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
      std::cerr << " (the address-space limit is " << limit.rlim_cur / 1024 << " KiB, ulimit -v)";
    }
    std::cerr << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "btit " << name << ": internal error: " << error.what() << "\n";
    return 3;
  }
}
