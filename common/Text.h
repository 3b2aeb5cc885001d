// Small text helpers shared by btit's messages.
#pragma once

#include <string>
#include <string_view>

namespace btit {

/// The strings of parts (any range of strings) joined by separator: "a, b, c".
template <typename Range>
std::string joined(const Range& parts, std::string_view separator = ", ") {
  std::string text;
  for (const auto& part : parts) {
    if (!text.empty()) {
      text.append(separator);
    }
    text.append(part);
  }
  return text;
}

}  // namespace btit
