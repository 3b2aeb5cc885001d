// Runs the btit binary and captures what it printed and how it exited.
#pragma once

#include <string>

namespace btit::testing {

/// Output of one command-line run.
struct CommandResult {
  int status = -1;     ///< Exit status (-1 if it did not exit normally).
  std::string out;     ///< Standard output.
  std::string err;     ///< Standard error.
};

/// Runs `btit ARGS` (ARGS is a shell-quoted string) from the repository root.
CommandResult runBtit(const std::string& args);

}  // namespace btit::testing
