#include "algorithms/btitstar/TerminationPolicy.h"

#include "algorithms/btitstar/ExhaustiveTermination.h"
#include "algorithms/btitstar/FirstIntersectionTermination.h"
#include "algorithms/btitstar/FirstIntersectionThenMeetTermination.h"
#include "algorithms/btitstar/MeetSafeTermination.h"
#include "algorithms/btitstar/MeetTermination.h"
#include "algorithms/btitstar/MmTermination.h"
#include "common/Error.h"

namespace btit::btitstar {

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::QueuesEmpty:
      return "queues-empty";
    case StopReason::OneQueueEmpty:
      return "one-queue-empty";
    case StopReason::Aborted:
      return "aborted";
    case StopReason::FirstIntersection:
      return "first-intersection";
    case StopReason::TC1a:
      return "TC1a";
    case StopReason::TC1b:
      return "TC1b";
    case StopReason::TC2:
      return "TC2";
    case StopReason::TC3:
      return "TC3";
    case StopReason::TC4:
      return "TC4";
    case StopReason::TC5:
      return "TC5";
    case StopReason::TC6:
      return "TC6";
    case StopReason::MmBound:
      return "mm-bound";
  }
  return "unknown";
}

std::vector<std::string> terminationPolicyNames() {
  return {"exhaustive", "first-intersection",          "meet-safe", "meet", "meet-tc2",
          "mm",         "first-intersection-then-meet"};
}

std::vector<std::string> soundTerminationPolicyNames() {
  std::vector<std::string> sound;
  for (const std::string& name : terminationPolicyNames()) {
    if (makeTerminationPolicy(name)->isSound()) {
      sound.push_back(name);
    }
  }
  return sound;
}

std::unique_ptr<TerminationPolicy> makeTerminationPolicy(const std::string& name) {
  if (name == "exhaustive") {
    return std::make_unique<ExhaustiveTermination>();
  }
  if (name == "first-intersection") {
    return std::make_unique<FirstIntersectionTermination>();
  }
  if (name == "meet-safe") {
    return std::make_unique<MeetSafeTermination>();
  }
  if (name == "meet") {
    return std::make_unique<MeetTermination>(MeetTermination::meet());
  }
  if (name == "meet-tc2") {
    return std::make_unique<MeetTermination>(MeetTermination::meetTc2());
  }
  if (name == "mm") {
    return std::make_unique<MmTermination>();
  }
  if (name == "first-intersection-then-meet") {
    return std::make_unique<FirstIntersectionThenMeetTermination>();
  }
  std::string allowed;
  for (const std::string& n : terminationPolicyNames()) {
    allowed += (allowed.empty() ? "" : ", ") + n;
  }
  throw InputError(
      describeInput("termination", "", "unknown policy \"" + name + "\"; allowed: " + allowed));
}

}  // namespace btit::btitstar
