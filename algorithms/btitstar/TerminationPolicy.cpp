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

namespace {

template <typename Policy>
std::function<std::unique_ptr<TerminationPolicy>()> make() {
  return [] { return std::make_unique<Policy>(); };
}

// The registry, built-in policies first. Adding a built-in policy is its class (a header of
// its own, listed in README.md) and one line here; docs/EXTENDING.md walks through it.
Registry<TerminationPolicyEntry>& registry() {
  static Registry<TerminationPolicyEntry> policies(
      "termination policy", "termination",
      {
          {"exhaustive", "both queues empty (one, while C = inf)", make<ExhaustiveTermination>()},
          {"first-intersection",
           "at the first improving meeting (the neighbour loop breaks, Alg. 2 l. 18-19)",
           make<FirstIntersectionTermination>()},
          {"meet-safe", "TC1a: before an expansion, min top key >= C", make<MeetSafeTermination>()},
          {"meet", "MEET faithfully: TC1a, TC1b, TC3-TC6",
           [] { return std::make_unique<MeetTermination>(MeetTermination::meet()); }},
          {"meet-tc2", "`meet` plus TC2 (epsilon = `minimumArcCost()`)",
           [] { return std::make_unique<MeetTermination>(MeetTermination::meetTc2()); }},
          {"mm", "U <= max(C_pr, fmin_F, fmin_B, gmin_F + gmin_B + eps), eps = `minimumArcCost()`",
           make<MmTermination>()},
          {"first-intersection-then-meet",
           "the paper's: first intersection when C0 = inf, else MEET's TC1, TC3-TC6 (no TC2)",
           make<FirstIntersectionThenMeetTermination>()},
      });
  return policies;
}

}  // namespace

const Registry<TerminationPolicyEntry>& terminationPolicies() {
  return registry();
}

void registerTerminationPolicy(TerminationPolicyEntry entry) {
  registry().checkName(entry);
  const std::unique_ptr<TerminationPolicy> sample = entry.create ? entry.create() : nullptr;
  if (!sample || sample->name() != entry.name) {
    throw InputError(describeInput("termination", "",
                                   "cannot register termination policy '" + entry.name +
                                       "': its create() must build a policy whose name() is '" +
                                       entry.name + "'" +
                                       (sample ? ", got '" + sample->name() + "'" : ", got none")));
  }
  registry().add(std::move(entry));
}

std::vector<std::string> terminationPolicyNames() {
  return terminationPolicies().names();
}

std::vector<std::string> soundTerminationPolicyNames() {
  std::vector<std::string> sound;
  for (const TerminationPolicyEntry& entry : terminationPolicies().entries()) {
    if (entry.create()->isSound()) {
      sound.push_back(entry.name);
    }
  }
  return sound;
}

std::unique_ptr<TerminationPolicy> makeTerminationPolicy(const std::string& name) {
  return terminationPolicies().find(name).create();
}

}  // namespace btit::btitstar
