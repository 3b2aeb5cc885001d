// Reading a JSON input file (problem, world, experiment descriptor) so that every way it can be
// bad is an InputError naming the file: missing, a directory, unreadable, malformed, a number
// beyond the range of a double, or nested too deeply.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>

#include "common/Error.h"

namespace btit {

/// A JSON value as an error message shows it: its text, cut to limit characters (a wrong-length
/// array in a large file would otherwise make a message of megabytes).
inline std::string shown(const nlohmann::json& value, std::size_t limit = 80) {
  std::string text = value.dump();
  if (text.size() <= limit) {
    return text;
  }
  text.resize(limit - 3);
  text += "...";
  return text;
}

/// Deepest nesting accepted in an input file. btit's formats nest a few levels; a bound keeps
/// a hostile file from exhausting the stack where a value is printed (nlohmann's dump()
/// recurses).
inline constexpr int kMaxJsonDepth = 64;

/// Parses the JSON file at path. cannotOpen is the complaint for a file that cannot be read
/// ("cannot open file"), malformed the prefix of every other complaint ("invalid JSON"); both
/// follow "PATH: ". Throws InputError, never another exception, for bad content.
inline nlohmann::json readJsonFile(const std::string& path, const std::string& cannotOpen,
                                   const std::string& malformed) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(describeInput(path, "", cannotOpen + ": it is a directory"));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(describeInput(path, "", cannotOpen));
  }
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    throw InputError(describeInput(path, "", cannotOpen + ": read error"));
  }
  const auto depthLimit = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth) {
      throw InputError(describeInput(
          path, "",
          malformed + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels"));
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.str(), depthLimit);
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's text gives line, column and the offending token (or the number that
    // overflows); drop its "[json.exception.parse_error.101] " prefix.
    std::string what = e.what();
    if (const auto prefixEnd = what.find("] "); prefixEnd != std::string::npos) {
      what = what.substr(prefixEnd + 2);
    }
    throw InputError(describeInput(path, "", malformed + ": " + what));
  }
}

}  // namespace btit
