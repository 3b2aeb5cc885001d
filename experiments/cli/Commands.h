// The subcommands of the `btit` command-line tool. Each takes the arguments after its name,
// writes its result to stdout, and returns the process exit status. Bad input is reported by
// throwing btit::InputError, which main() turns into a message on stderr and exit status 2.
#pragma once

#include <string>
#include <vector>

namespace btit::cli {

using Args = std::vector<std::string>;

/// `btit steer --system NAME --from X0 --to X1 [--at T]`: one steering problem as JSON.
int runSteer(const Args& args);

/// `btit plan PROBLEM.json --planner NAME [...]`: plan, print costs, write a solution file.
int runPlan(const Args& args);

/// `btit run DESCRIPTOR --out DIR [...]`: run an experiment's trials in worker processes.
int runRun(const Args& args);

/// `btit validate DESCRIPTOR`: resolve and check a descriptor, print it, run nothing.
int runValidate(const Args& args);

/// `btit merge DIR... --out OUT [--allow-mixed]`: join results directories (shards) of one
/// experiment.
int runMerge(const Args& args);

/// `btit status DIR... [--shard I/N]`: trials recorded and missing (exit status 1 if any).
int runStatus(const Args& args);

/// `btit list [KIND...] [--markdown|--json]`: the registered components of each kind.
int runList(const Args& args);

/// `btit view RECORDING... -o PAGE.html`: recordings of `btit plan --record` as a web page.
int runView(const Args& args);

/// `btit export-ompl DIR -o LOG`: write a results directory as an OMPL benchmark log.
int runExportOmpl(const Args& args);

/// `btit world --family NAME --parameter X --seed S -o FILE`: one world of a world family.
int runWorld(const Args& args);

}  // namespace btit::cli
