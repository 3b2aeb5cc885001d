// `btit view`: recordings of `btit plan --record` as one self-contained web page
// (docs/RECORDING.md).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/recording/RecordingReader.h"
#include "common/Error.h"
#include "common/Files.h"
#include "experiments/cli/Commands.h"
#include "experiments/cli/Options.h"
#include "experiments/cli/RecordingFile.h"
#include "experiments/view/ViewerAssets.h"

namespace btit::cli {

namespace {

constexpr const char* kUsage =
    "usage: btit view RECORDING... -o PAGE.html [--title TEXT]\n"
    "  Writes one self-contained HTML page (its script, style and the recordings inside it; no\n"
    "  network) that replays the recordings of `btit plan --record` side by side: the world,\n"
    "  the samples, both trees, the invalid edges, the incumbent, the queue tops and the\n"
    "  termination checks at any step, with a timeline, play/pause and steps by expansion and\n"
    "  by batch. At most 4 recordings. Every recording is checked first (a damaged or foreign\n"
    "  file is refused, exit status 2, and no page is written).\n";

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const std::uint32_t v = (bytes[k] << 16) | (bytes[k + 1] << 8) | bytes[k + 2];
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += digits[(v >> 6) & 63];
    out += digits[v & 63];
  }
  if (k + 1 == bytes.size()) {
    const std::uint32_t v = bytes[k] << 16;
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += "==";
  } else if (k + 2 == bytes.size()) {
    const std::uint32_t v = (bytes[k] << 16) | (bytes[k + 1] << 8);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += digits[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The page template with its @NAME@ placeholders replaced (in the template only, never in what
// is inserted).
std::string fillTemplate(std::string_view page,
                         const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  std::size_t at = 0;
  while (at < page.size()) {
    const std::size_t open = page.find('@', at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page.find('@', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view name = page.substr(open + 1, close - open - 1);
    bool replaced = false;
    for (const auto& [key, value] : values) {
      if (name == key) {
        out.append(page.substr(at, open - at));
        out += value;
        at = close + 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) {
      out.append(page.substr(at, open + 1 - at));
      at = open + 1;
    }
  }
  out.append(page.substr(std::min(at, page.size())));
  return out;
}

}  // namespace

int runView(const Args& args) {
  for (const auto& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
  }
  const ViewArgs options = parseViewArgs(args);
  std::string data;
  std::string names;
  for (const std::string& path : options.recordings) {
    // Read once: the page embeds the very bytes that were checked.
    const std::vector<std::uint8_t> file = readRecordingFile(path);
    const std::vector<std::uint8_t> bytes = inflateIfGzip(file, path);
    {
      const recording::Recording recording(bytes, path);
      recording.validate();
    }
    const std::vector<std::uint8_t>& embedded = isGzip(file) ? file : gzipBytes(bytes);
    const std::string name = std::filesystem::path(path).filename().string();
    names += (names.empty() ? "" : ", ") + name;
    data += "<script type=\"application/x-btit-recording\" data-name=\"" + escapeHtml(name) +
            "\">" + base64(embedded) + "</script>\n";
  }
  const std::string title =
      escapeHtml(options.title.empty() ? "btit replay: " + names : options.title);
  const std::string page = fillTemplate(view::kPageHtml, {{"TITLE", title},
                                                          {"CSS", std::string(view::kPageCss)},
                                                          {"JS", std::string(view::kPageJs)},
                                                          {"DATA", data}});
  writeFileAtomically(options.out, page, "page");
  std::cout << "wrote " << options.out << " (" << options.recordings.size() << " recording"
            << (options.recordings.size() == 1 ? "" : "s") << ", " << page.size() << " bytes)\n";
  return 0;
}

}  // namespace btit::cli
