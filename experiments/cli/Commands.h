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

}  // namespace btit::cli
