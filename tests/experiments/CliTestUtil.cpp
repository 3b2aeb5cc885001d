#include "CliTestUtil.h"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace btit::testing {

namespace {

std::string slurp(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

CommandResult runBtit(const std::string& args) {
  char errTemplate[] = "/tmp/btit-cli-err-XXXXXX";
  const int fd = mkstemp(errTemplate);
  if (fd >= 0) close(fd);
  const std::string command = std::string("cd '") + BTIT_SOURCE_DIR + "' && '" + BTIT_BINARY +
                              "' " + args + " 2>'" + errTemplate + "'";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t count = 0;
  while ((count = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, count);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = slurp(errTemplate);
  std::remove(errTemplate);
  return result;
}

}  // namespace btit::testing
