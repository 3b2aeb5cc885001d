// The replay driver of the normal (g++) build: runs a fuzz target over every file of the
// folders given on the command line (its committed corpus and its regressions), so CTest checks
// every corpus entry and every past finding without clang. An uncaught exception or a violated
// contract ends the process with a failure; a folder without any file fails too (a wrong path
// must not pass as "nothing failed").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "FuzzSupport.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR|FILE...\n", argv[0]);
    return 2;
  }
  std::size_t total = 0;
  for (int a = 1; a < argc; ++a) {
    std::vector<fs::path> files;
    if (fs::is_directory(argv[a])) {
      for (const auto& entry : fs::directory_iterator(argv[a])) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
    } else if (fs::is_regular_file(argv[a])) {
      files.push_back(argv[a]);
    }
    if (files.empty()) {
      std::fprintf(stderr, "%s: no input files\n", argv[a]);
      return 1;
    }
    std::sort(files.begin(), files.end());
    for (const auto& path : files) {
      std::ifstream in(path, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
      std::fprintf(stderr, "replay %s (%zu bytes)\n", path.c_str(), bytes.size());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    std::printf("%s: %zu inputs replayed\n", argv[a], files.size());
    total += files.size();
  }
  std::printf("%zu inputs replayed, none failed\n", total);
  return 0;
}
