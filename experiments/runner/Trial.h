// One trial, run inside its own child process forked by the runner: plans and reports on file
// descriptor 3, so that a crash takes only this trial down and the parent can measure its peak
// memory.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/runner/Descriptor.h"

namespace btit::runner {

/// The descriptor the child reports its events on.
constexpr int kTrialEventFd = 3;

/// The exit status of a child that failed for its environment, not its planner (out of memory,
/// no descriptor left): the runner does not record such a trial (EX_TEMPFAIL of sysexits.h).
constexpr int kTrialEnvironmentExit = 75;

/// The child's side, in a process forked from the runner (which never touches OMPL, so the
/// seed takes effect): plans configuration configIndex of experiment with seed, writes one
/// "start" event line (the planner's resolved parameters and adapter options) and one "done"
/// event line (the outcome; "suspended": true when the process was stopped and continued
/// meanwhile, which makes the runner run the trial again) to kTrialEventFd, and ends the
/// process. The debug hook
/// BTIT_RUNNER_FAULT (README) makes a chosen trial abort() or hang after its start event.
[[noreturn]] void runTrialChild(const Experiment& experiment, std::size_t configIndex, long trial,
                                std::uint32_t seed);

/// Progress property values as JSON: numbers where they parse ("inf" becomes null), keyed by
/// the property name without its OMPL type suffix ("best cost DOUBLE" -> "best cost").
nlohmann::json progressToJson(const std::map<std::string, std::string>& properties);

}  // namespace btit::runner
