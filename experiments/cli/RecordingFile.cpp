#include "experiments/cli/RecordingFile.h"

#include <zlib.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "common/Error.h"
#include "common/Files.h"

namespace btit::cli {

namespace {

// zlib's windowBits for a gzip wrapper (15 + 16), and for inflate, gzip or zlib (15 + 32).
constexpr int kGzipWindow = 15 + 16;
constexpr int kAutoWindow = 15 + 32;

// Largest recording file read (compressed or not): a 2 s lab_dir recording is 2-3 MB.
constexpr std::size_t kMaxRecordingFileBytes = std::size_t{2} << 30;

}  // namespace

bool isGzip(const std::vector<std::uint8_t>& bytes) {
  return bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b;
}

std::vector<std::uint8_t> gzipBytes(const std::vector<std::uint8_t>& bytes, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, kGzipWindow, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib: deflateInit2 failed");
  }
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> chunk(1 << 20);
  std::size_t offset = 0;
  int status = Z_OK;
  do {
    // zlib counts in unsigned int: feed at most 1 GiB at a time.
    const std::size_t rest = bytes.size() - offset;
    const std::size_t take = std::min<std::size_t>(rest, std::size_t{1} << 30);
    z.next_in = const_cast<Bytef*>(bytes.data() + offset);
    z.avail_in = static_cast<uInt>(take);
    const int flush = take == rest ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = chunk.data();
      z.avail_out = static_cast<uInt>(chunk.size());
      status = deflate(&z, flush);
      out.insert(out.end(), chunk.data(), chunk.data() + (chunk.size() - z.avail_out));
    } while (z.avail_out == 0);
    offset += take;
  } while (status != Z_STREAM_END);
  deflateEnd(&z);
  return out;
}

void writeGzipFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::vector<std::uint8_t> compressed = gzipBytes(bytes, 1);
  writeFileAtomically(path, std::string(compressed.begin(), compressed.end()), "recording");
}

std::vector<std::uint8_t> readRecordingFile(const std::string& path) {
  // InputFile checks the type on the open descriptor too (opened without blocking): a FIFO
  // put in the file's place after a check by name would otherwise hang the read.
  InputFile file(path, "cannot read the recording");
  const std::string text = file.readAll(kMaxRecordingFileBytes);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

std::vector<std::uint8_t> readMaybeGzipFile(const std::string& path) {
  return inflateIfGzip(readRecordingFile(path), path);
}

std::vector<std::uint8_t> inflateIfGzip(std::vector<std::uint8_t> bytes, const std::string& path) {
  if (!isGzip(bytes)) return bytes;
  z_stream z{};
  if (inflateInit2(&z, kAutoWindow) != Z_OK) throw std::runtime_error("zlib: inflateInit2 failed");
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> chunk(1 << 20);
  z.next_in = bytes.data();
  z.avail_in =
      static_cast<uInt>(std::min<std::size_t>(bytes.size(), std::numeric_limits<uInt>::max()));
  int status = Z_OK;
  while (status != Z_STREAM_END) {
    z.next_out = chunk.data();
    z.avail_out = static_cast<uInt>(chunk.size());
    status = inflate(&z, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END) {
      const std::string why = status == Z_BUF_ERROR ? "cut short" : (z.msg ? z.msg : "damaged");
      inflateEnd(&z);
      throw InputError(describeInput(path, "", "gzip stream " + why));
    }
    out.insert(out.end(), chunk.data(), chunk.data() + (chunk.size() - z.avail_out));
  }
  inflateEnd(&z);
  return out;
}

}  // namespace btit::cli
