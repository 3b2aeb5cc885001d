#include "experiments/runner/Version.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>

#include "GitDescribe.h"  // BTIT_GIT_DESCRIBE, written at build time

namespace btit::runner {

namespace {

std::string gitDescribeNow() {
  const std::string command =
      std::string("git -C '") + BTIT_SOURCE_DIR + "' describe --always --dirty --tags 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return "";
  }
  std::array<char, 256> buffer{};
  std::string text;
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) {
    text += buffer.data();
  }
  if (pclose(pipe) != 0) {
    return "";
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) {
    text.pop_back();
  }
  return text;
}

}  // namespace

std::string hostName() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) {
    return "unknown";
  }
  return name.data();
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  gmtime_r(&now, &parts);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text.data();
}

nlohmann::json versionInfo() {
  nlohmann::json info = {{"btit", BTIT_VERSION},
                         {"git_describe_build", BTIT_GIT_DESCRIBE},
                         {"host", hostName()},
                         {"created", utcNow()}};
  const std::string now = gitDescribeNow();
  info["git_describe_runtime"] = now.empty() ? nlohmann::json() : nlohmann::json(now);
  return info;
}

std::string versionString() {
  return std::string(BTIT_VERSION) + " (git " + BTIT_GIT_DESCRIBE + ")";
}

}  // namespace btit::runner
