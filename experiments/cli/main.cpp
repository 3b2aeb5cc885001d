// btit: the command-line front end (experiments/cli/CommandLine.h). `btit help` lists the
// subcommands.
#include "experiments/cli/CommandLine.h"

int main(int argc, char** argv) {
  return btit::cli::main(argc, argv);
}
