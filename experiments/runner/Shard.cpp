#include "experiments/runner/Shard.h"

#include <charconv>

#include "common/Error.h"

namespace btit::runner {

namespace {

bool parsePart(const std::string& text, long& value) {
  if (text.empty() || text.size() > 9) {
    return false;
  }
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !parsePart(text.substr(0, slash), shard.index) ||
      !parsePart(text.substr(slash + 1), shard.count)) {
    throw InputError(describeInput("--shard", "", "expects I/N (e.g. 2/4), got '" + text + "'"));
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw InputError(
        describeInput("--shard", "", "needs 1 <= I <= N and N >= 1, got '" + text + "'"));
  }
  return shard;
}

}  // namespace btit::runner
