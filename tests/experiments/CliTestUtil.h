// Runs the btit binary from the repository root, through the runner tests' shell helper.
#pragma once

#include <string>

#include "tests/runner/RunnerTestSupport.h"

namespace btit::testing {

/// Output of one command-line run: exit status, stdout, stderr.
using CommandResult = Shell;

/// Runs `btit ARGS` (ARGS is a shell-quoted string) from the repository root.
inline CommandResult runBtit(const std::string& args) {
  return shell(std::string("cd '") + BTIT_SOURCE_DIR + "' && " + btit(args));
}

}  // namespace btit::testing
