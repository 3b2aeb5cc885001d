// Fuzz target `merge`: `btit merge` of two shards (experiments/runner/Merge.h). The input is
// split at its first byte 0xFF into the trials.jsonl of shard a and of shard b (no 0xFF: all of
// it is a's, b is empty), each in a results directory of the experiment
// tests/runner/data/tiny.json; they are merged into a fresh directory.
//
// Contract: either btit::InputError with no merged directory left behind (nor a staging one),
// or a merged directory whose records read back (every one checked), as many as the shards'
// records together, each (label, trial) once, in ordinal order.
#include <filesystem>
#include <sstream>
#include <string>

#include "FuzzSupport.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/Merge.h"
#include "experiments/runner/TrialRecord.h"

namespace {

namespace fs = std::filesystem;
using btit::fuzz::violated;

const btit::runner::Experiment& experiment() {
  static const btit::runner::Experiment tiny = btit::runner::resolveDescriptor(
      std::string(BTIT_SOURCE_DIR) + "/tests/runner/data/tiny.json");
  return tiny;
}

// A shard directory holding the experiment's descriptor and the given trials.jsonl.
std::string shard(const std::string& name, const std::string& trials) {
  const fs::path directory = btit::fuzz::scratch() / name;
  fs::remove_all(directory);
  fs::create_directories(directory);
  const std::string descriptor = experiment().resolved.dump(2);
  btit::fuzz::writeInput(directory / "descriptor.json",
                         reinterpret_cast<const std::uint8_t*>(descriptor.data()),
                         descriptor.size());
  btit::fuzz::writeInput(directory / "trials.jsonl",
                         reinterpret_cast<const std::uint8_t*>(trials.data()), trials.size());
  return directory.string();
}

// The records a shard's trials.jsonl holds, or -1 when the reader refuses it.
long countRecords(const std::string& directory) {
  try {
    return static_cast<long>(
        btit::runner::readTrials(directory + "/trials.jsonl", experiment()).size());
  } catch (const btit::InputError&) {
    return -1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\xff');
  const std::string a = shard("a", input.substr(0, split));
  const std::string b = shard("b", split == std::string::npos ? "" : input.substr(split + 1));
  const std::string out = (btit::fuzz::scratch() / "merged").string();
  fs::remove_all(out);
  std::ostringstream log;
  try {
    btit::runner::mergeResults({a, b}, out, log);
  } catch (const btit::InputError&) {
    if (fs::exists(out)) violated("a refused merge left its directory");
    for (const auto& entry : fs::directory_iterator(btit::fuzz::scratch())) {
      if (entry.path().filename().string().find(".merging-") != std::string::npos) {
        violated("a refused merge left its staging directory");
      }
    }
    return 0;
  }
  const long shards = countRecords(a) + countRecords(b);
  std::vector<nlohmann::json> merged;
  try {
    merged = btit::runner::readTrials(out + "/trials.jsonl", experiment());
  } catch (const btit::InputError& error) {
    violated(std::string("the merged records do not read back: ") + error.what());
  }
  if (static_cast<long>(merged.size()) != shards) violated("merged records lost or added");
  for (std::size_t k = 1; k < merged.size(); ++k) {
    if (merged[k - 1].at("ordinal").get<long>() > merged[k].at("ordinal").get<long>()) {
      violated("merged records out of ordinal order");
    }
  }
  return 0;
}
