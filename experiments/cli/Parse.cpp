#include "experiments/cli/Parse.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "common/Error.h"

namespace btit::cli {

const std::string& requireValue(const Args& args, std::size_t& k, const std::string& option) {
  if (k + 1 >= args.size()) throw InputError(option + ": missing value");
  return args[++k];
}

double parseDouble(const std::string& text, const std::string& option) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  while (begin < end && *begin == ' ') ++begin;
  if (begin < end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || begin == end) {
    throw InputError(option + ": not a number: '" + text + "'");
  }
  if (!std::isfinite(value)) throw InputError(option + ": must be finite, got '" + text + "'");
  return value;
}

long parseInteger(const std::string& text, const std::string& option, long lowest, long highest) {
  long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
    throw InputError(option + ": not an integer: '" + text + "'");
  }
  if (value < lowest || value > highest) {
    throw InputError(option + ": must be in [" + std::to_string(lowest) + ", " +
                     std::to_string(highest) + "], got " + text);
  }
  return value;
}

Eigen::VectorXd parseVector(const std::string& text, const std::string& option, int expected) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    values.push_back(parseDouble(item, option + "[" + std::to_string(values.size()) + "]"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected >= 0 && static_cast<int>(values.size()) != expected) {
    throw InputError(option + ": expected " + std::to_string(expected) +
                     " comma-separated values, got " + std::to_string(values.size()) + " in '" +
                     text + "'");
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::string formatDouble(double value) {
  if (!std::isfinite(value)) return value > 0 ? "1e999" : (value < 0 ? "-1e999" : "null");
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  return std::string(buffer, ptr);
}

}  // namespace btit::cli
