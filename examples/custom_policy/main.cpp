// custom_btit: btit's command line with one more termination policy. It registers the policy
// and hands over to btit::cli::main, so every subcommand knows it: `custom_btit list
// termination`, `custom_btit plan P.json --planner btitstar --set
// termination=meet-safe-within-5pct`, and `custom_btit run custom_policy_dir.json --out R`,
// whose trials run in processes forked from this one (btit loads nothing at run time: the
// program that runs the experiment is the one that registered the policy).
#include "WithinFactorTermination.h"
#include "experiments/cli/CommandLine.h"

int main(int argc, char** argv) {
  example::registerWithinFactorTermination();
  return btit::cli::main(argc, argv);
}
