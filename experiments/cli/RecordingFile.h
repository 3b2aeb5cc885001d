// Recording files on disk (docs/RECORDING.md "The file"): the recording's stream, gzip-compressed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace btit::cli {

/// Writes bytes gzip-compressed (level 1: a 2 s lab_dir recording compresses in 0.4 s instead
/// of 0.9 s at level 6, 8% larger) to path, through a temporary file beside it renamed into
/// place, so that a failed write leaves any earlier file untouched. InputError naming path.
void writeGzipFile(const std::string& path, const std::vector<std::uint8_t>& bytes);

/// The bytes of path, gunzipped when it is a gzip file (as is otherwise). InputError naming
/// path when it cannot be read or its gzip stream is damaged or cut short.
std::vector<std::uint8_t> readMaybeGzipFile(const std::string& path);

/// The bytes of path as they are on disk, read once from a descriptor checked to be a regular
/// file (a FIFO or a directory is an InputError naming path, never a read that blocks).
std::vector<std::uint8_t> readRecordingFile(const std::string& path);

/// bytes gunzipped when they are a gzip stream (as they are otherwise); InputError naming path
/// when the stream is damaged or cut short.
std::vector<std::uint8_t> inflateIfGzip(std::vector<std::uint8_t> bytes, const std::string& path);

/// bytes as a gzip stream at zlib's level (1 fastest .. 9 smallest).
std::vector<std::uint8_t> gzipBytes(const std::vector<std::uint8_t>& bytes, int level = 6);

/// Whether bytes start with the gzip magic.
bool isGzip(const std::vector<std::uint8_t>& bytes);

}  // namespace btit::cli
