#include "RunnerTestSupport.h"

#include <stdlib.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace btit::testing {

std::string readText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

Shell shell(const std::string& command) {
  char errTemplate[] = "/tmp/btit-runner-err-XXXXXX";
  const int fd = mkstemp(errTemplate);
  if (fd >= 0) close(fd);
  const std::string full = "{ " + command + " ; } 2>'" + errTemplate + "'";
  Shell result;
  FILE* pipe = popen(full.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t count = 0;
  while ((count = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, count);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = readText(errTemplate);
  std::remove(errTemplate);
  return result;
}

std::string btit(const std::string& args) {
  return std::string("'") + BTIT_BINARY + "' " + args;
}

std::string dataFile(const std::string& name) {
  return std::string(BTIT_SOURCE_DIR) + "/tests/runner/data/" + name;
}

ScratchDirectory::ScratchDirectory() {
  char name[] = "/tmp/btit-runner-test-XXXXXX";
  path_ = mkdtemp(name);
}

ScratchDirectory::~ScratchDirectory() {
  std::filesystem::remove_all(path_);
}

std::vector<nlohmann::json> trialRecords(const std::string& directory) {
  std::vector<nlohmann::json> records;
  std::istringstream lines(readText(directory + "/trials.jsonl"));
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty()) records.push_back(nlohmann::json::parse(line));
  }
  return records;
}

}  // namespace btit::testing
