// Shared by btit's fuzz targets (tests/fuzz/README.md). Each target is one
// LLVMFuzzerTestOneInput: libFuzzer drives it in the clang build (scripts/fuzz.sh), and
// ReplayMain.cpp runs it over the committed corpus and regressions in the normal build (CTest).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

/// The entry point every target defines; returns 0 (libFuzzer's convention).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace btit::fuzz {

/// A scratch folder of this process, removed at exit; the loaders read files, so a target
/// writes its input there.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path folder = [] {
    namespace fs = std::filesystem;
    const fs::path path = fs::temp_directory_path() / ("btit-fuzz-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch(), ignored);
    });
    return path;
  }();
  return folder;
}

/// Writes the input bytes to path (replacing it) and returns path as a string.
inline std::string writeInput(const std::filesystem::path& path, const std::uint8_t* data,
                              std::size_t size) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  file.close();
  if (!file) std::abort();  // the scratch folder is broken: not a finding of the target
  return path.string();
}

/// A violated contract: prints what and aborts, so libFuzzer (or the replay) reports it.
[[noreturn]] void violated(const std::string& what);

}  // namespace btit::fuzz
