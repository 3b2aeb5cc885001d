#include "experiments/runner/Seeds.h"

namespace btit::runner {

namespace {

std::uint64_t fnv1a(std::uint64_t hash, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint32_t deriveSeed(std::uint32_t base, const std::string& label, long trial) {
  // Fixed-width little-endian encodings keep seeds identical across platforms; the label's
  // length is hashed too so that ("ab", 1) and ("a", ...) cannot collide by concatenation.
  unsigned char encoded[8];
  std::uint64_t hash = 14695981039346656037ULL;
  for (int i = 0; i < 4; ++i) {
    encoded[i] = static_cast<unsigned char>(base >> (8 * i));
  }
  hash = fnv1a(hash, encoded, 4);
  const std::uint64_t length = label.size();
  for (int i = 0; i < 8; ++i) {
    encoded[i] = static_cast<unsigned char>(length >> (8 * i));
  }
  hash = fnv1a(hash, encoded, 8);
  hash = fnv1a(hash, label.data(), label.size());
  const auto index = static_cast<std::uint64_t>(trial);
  for (int i = 0; i < 8; ++i) {
    encoded[i] = static_cast<unsigned char>(index >> (8 * i));
  }
  hash = fnv1a(hash, encoded, 8);
  return static_cast<std::uint32_t>(splitMix64(hash) % 2147483647ULL) + 1U;
}

}  // namespace btit::runner
