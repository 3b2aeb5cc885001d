// Fuzz target `records`: the trial-record reader every results-directory command uses
// (experiments/runner/TrialRecord.h: what resume, merge and export-ompl read). The input is the
// bytes of a trials.jsonl of the experiment tests/runner/data/tiny.json (two configurations,
// two trials).
//
// Contract: either btit::InputError, or records that each pass checkTrialRecord again, with no
// (label, trial) twice, as many as the whole lines, whose whole lines and torn tail together
// are the input.
#include <set>
#include <string>

#include "FuzzSupport.h"
#include "common/Error.h"
#include "experiments/runner/Descriptor.h"
#include "experiments/runner/TrialRecord.h"

namespace {

using btit::fuzz::violated;

const btit::runner::Experiment& experiment() {
  static const btit::runner::Experiment tiny = btit::runner::resolveDescriptor(
      std::string(BTIT_SOURCE_DIR) + "/tests/runner/data/tiny.json");
  return tiny;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = (btit::fuzz::scratch() / "trials.jsonl").string();
  btit::fuzz::writeInput(path, data, size);
  std::set<btit::runner::TrialKey> keys;
  long records = 0;
  btit::runner::TrialsScan scan;
  try {
    scan = btit::runner::scanTrials(
        path, experiment(), [&](nlohmann::json&& record, const btit::runner::TrialKey& key) {
          ++records;
          if (!keys.insert(key).second) violated("a trial accepted twice");
          try {
            if (btit::runner::checkTrialRecord(record, experiment(), "again") != key) {
              violated("the record's key changed when checked again");
            }
          } catch (const btit::InputError& error) {
            violated(std::string("an accepted record fails its check: ") + error.what());
          }
        });
  } catch (const btit::InputError&) {
    return 0;
  }
  if (records != scan.lines) violated("records and whole lines differ in number");
  if (scan.wholeBytes + scan.torn.size() != size) violated("bytes lost between lines and tail");
  if (scan.torn.find('\n') != std::string::npos) violated("a torn tail with a newline");
  return 0;
}
