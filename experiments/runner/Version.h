// What built the results: btit's version and git description, for DIR/version.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace btit::runner {

/// {"btit": project version, "git_describe_build": at configure time, "git_describe_runtime":
/// of the source tree now (when git and the tree are there), "host", "created" (UTC)}.
nlohmann::json versionInfo();

/// One short string for trial records: "0.1.0 (git DESCRIBE)".
std::string versionString();

/// This machine's host name.
std::string hostName();

/// The current UTC time as ISO 8601, e.g. "2026-12-12T11:20:00Z".
std::string utcNow();

}  // namespace btit::runner
