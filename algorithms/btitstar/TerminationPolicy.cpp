#include "algorithms/btitstar/TerminationPolicy.h"

#include "algorithms/btitstar/MeetTermination.h"
#include "algorithms/btitstar/MmTermination.h"
#include "common/Error.h"

namespace btit::btitstar {

namespace {

/// `exhaustive`: search until both queues are empty (pruning against C still applies).
class ExhaustiveTermination : public TerminationPolicy {
 public:
  std::string name() const override { return "exhaustive"; }
};

/// `first-intersection`: stop at the first improving meeting (Alg. 2 l. 18-19), every search.
class FirstIntersectionTermination : public TerminationPolicy {
 public:
  std::string name() const override { return "first-intersection"; }
  bool onMeeting(const SearchState&, Direction, VertexId, VertexId, double,
                 bool improving) override {
    return improving;
  }
};

}  // namespace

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

std::unique_ptr<TerminationPolicy> makeTerminationPolicy(const std::string& name) {
  if (name == "exhaustive") {
    return std::make_unique<ExhaustiveTermination>();
  }
  if (name == "first-intersection") {
    return std::make_unique<FirstIntersectionTermination>();
  }
  if (name == "meet-safe") {
    return std::make_unique<Tc1aTermination>();
  }
  if (name == "meet") {
    return std::make_unique<MeetTermination>("meet", MeetConditions{});
  }
  if (name == "meet-tc2") {
    MeetConditions withTc2;
    withTc2.tc2 = true;
    return std::make_unique<MeetTermination>("meet-tc2", withTc2);
  }
  if (name == "mm") {
    return std::make_unique<MmTermination>();
  }
  if (name == "first-intersection-then-meet") {
    return std::make_unique<FirstIntersectionThenMeet>();
  }
  std::string allowed;
  for (const std::string& n : terminationPolicyNames()) {
    allowed += (allowed.empty() ? "" : ", ") + n;
  }
  throw InputError(
      describeInput("termination", "", "unknown policy \"" + name + "\"; allowed: " + allowed));
}

}  // namespace btit::btitstar
