// btit's whole command line (`btit COMMAND [ARGS]`) as a function.
#pragma once

namespace btit::cli {

/// Runs the `btit` subcommand named by argv[1] with the arguments after it and returns the exit
/// status: `btit help` lists the subcommands, an InputError is printed as
/// "btit COMMAND: error: ..." with status 2. A program that registers its own components
/// (btitstar::registerTerminationPolicy, algorithms::registerPlanner) and then calls this is
/// `btit` with those components: its `plan`, `run` (whose trial processes it forks) and
/// `list` know them (docs/EXTENDING.md).
int main(int argc, char** argv);

}  // namespace btit::cli
