// Errors shared by every btit module.
#pragma once

#include <stdexcept>
#include <string>

namespace btit {

/// Bad input from a user: a file, a field, or a value that btit refuses, or an environment the
/// user controls that refuses btit (a full or read-only file system, a FIFO where a file
/// belongs, a limit on descriptors or memory). The message names what is wrong (file, field,
/// value, the operating system's reason); the command-line tool prints it and exits with
/// status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Joins a source (file name or "--option"), a field path and a complaint into one message,
/// e.g. "lab.json: obstacles[2].size[1]: must be positive, got -0.3".
inline std::string describeInput(const std::string& source, const std::string& field,
                                 const std::string& complaint) {
  std::string message = source;
  if (!field.empty()) message += (message.empty() ? "" : ": ") + field;
  return message + ": " + complaint;
}

}  // namespace btit
