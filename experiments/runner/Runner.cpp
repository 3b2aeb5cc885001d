#include "experiments/runner/Runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <iostream>
#include <list>
#include <stdexcept>
#include <vector>

#include "common/Error.h"
#include "experiments/runner/Machine.h"
#include "experiments/runner/Progress.h"
#include "experiments/runner/ResultsDirectory.h"
#include "experiments/runner/Seeds.h"
#include "experiments/runner/Trial.h"
#include "experiments/runner/Version.h"

namespace btit::runner {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// Setup (problem, adapter, planner) must report its start within this time.
constexpr double kSetupLimit = 60.0;
// Of a trial's stderr (OMPL warnings, assertion messages), the record keeps the tail.
constexpr std::size_t kStderrTail = 2000;

volatile std::sig_atomic_t gStop = 0;

void onStop(int) {
  gStop = 1;
}

struct PendingTrial {
  std::size_t config;
  long trial;
  long ordinal;
};

struct Child {
  PendingTrial job;
  std::uint32_t seed = 0;
  pid_t pid = -1;
  int eventFd = -1;
  int errFd = -1;
  std::string events;
  std::string err;
  Clock::time_point spawned;
  Clock::time_point deadline;
  Clock::time_point reaped;
  bool started = false;
  bool killed = false;
};

// A pipe whose ends are numbered above the child's standard descriptors and its event
// descriptor, so that the child's dup2 never meets an fd already in place.
void makePipe(int ends[2]) {
  int raw[2];
  if (::pipe2(raw, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  for (int k = 0; k < 2; ++k) {
    ends[k] = ::fcntl(raw[k], F_DUPFD_CLOEXEC, 10);
    ::close(raw[k]);
  }
}

bool readAvailable(int fd, std::string& into) {
  char buffer[65536];
  for (;;) {
    const ssize_t count = ::read(fd, buffer, sizeof buffer);
    if (count > 0) {
      into.append(buffer, static_cast<std::size_t>(count));
      continue;
    }
    if (count == 0) {
      return false;  // end of file
    }
    if (errno == EINTR) {
      continue;
    }
    return errno == EAGAIN || errno == EWOULDBLOCK;
  }
}

// The forked child's side: standard descriptors and the event descriptor wired to the pipes,
// nothing else of the runner's open, the runner's signal handlers undone.
[[noreturn]] void becomeTrial(const Experiment& experiment, const PendingTrial& job,
                              std::uint32_t seed, int events, int err) {
  const int null = ::open("/dev/null", O_RDWR);
  if (::dup2(null, 0) < 0 || ::dup2(null, 1) < 0 || ::dup2(err, 2) < 0 ||
      ::dup2(events, kTrialEventFd) < 0) {
    std::_Exit(6);
  }
  ::closefrom(kTrialEventFd + 1);
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  ::signal(SIGPIPE, SIG_DFL);
  try {
    runTrialChild(experiment, job.config, job.trial, seed);
  } catch (const std::exception& error) {
    const std::string message = std::string("trial failed: ") + error.what() + "\n";
    // The exit status says it failed; the message is a courtesy, so a failed write is moot.
    [[maybe_unused]] const ssize_t written = ::write(2, message.data(), message.size());
    std::_Exit(3);
  }
}

Child spawnTrial(const Experiment& experiment, const PendingTrial& job) {
  Child child;
  child.job = job;
  child.seed = deriveSeed(experiment.seed, experiment.configs[job.config].label, job.trial);
  int events[2];
  int err[2];
  makePipe(events);
  makePipe(err);
  // Buffered output would be written twice, once by each process.
  std::cout.flush();
  std::cerr.flush();
  child.spawned = Clock::now();
  // fork without exec: the trial inherits the parsed experiment and skips loading the program
  // again (about 15 ms a trial). Safe because the runner is single-threaded and never touches
  // OMPL, so the child's ompl::RNG::setSeed comes before any generator exists.
  child.pid = ::fork();
  if (child.pid == 0) {
    becomeTrial(experiment, job, child.seed, events[1], err[1]);
  }
  ::close(events[1]);
  ::close(err[1]);
  if (child.pid < 0) {
    ::close(events[0]);
    ::close(err[0]);
    throw std::runtime_error(std::string("cannot fork a trial process: ") + std::strerror(errno));
  }
  child.deadline = child.spawned + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(kSetupLimit));
  ::fcntl(events[0], F_SETFL, O_NONBLOCK);
  ::fcntl(err[0], F_SETFL, O_NONBLOCK);
  child.eventFd = events[0];
  child.errFd = err[0];
  return child;
}

// Turns the first complete "start" event into the trial's real budget: planning starts now.
void noteEvents(Child& child, double timeLimit) {
  if (!child.started && child.events.find('\n') != std::string::npos) {
    child.started = true;
    child.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(timeLimit + kOverrunGrace));
  }
}

json parseEvent(const std::string& events, const std::string& name) {
  std::size_t begin = 0;
  while (begin < events.size()) {
    const std::size_t end = events.find('\n', begin);
    if (end == std::string::npos) {
      break;
    }
    try {
      json event = json::parse(events.substr(begin, end - begin));
      if (event.value("event", "") == name) {
        return event;
      }
    } catch (const json::parse_error&) {
      // A line garbled by a crash mid-write carries nothing usable.
    }
    begin = end + 1;
  }
  return json();
}

json makeRecord(const Experiment& experiment, const Child& child, int status,
                const struct rusage& usage, long jobs) {
  const PlannerConfig& config = experiment.configs[child.job.config];
  const json start = parseEvent(child.events, "start");
  const json done = parseEvent(child.events, "done");
  const double wall = std::chrono::duration<double>(child.reaped - child.spawned).count();
  json record = {
      {"label", config.label},
      {"planner", config.planner},
      {"trial", child.job.trial},
      {"ordinal", child.job.ordinal},
      {"seed", child.seed},
      {"time_limit", experiment.time},
      {"parameters", start.is_object() ? start.at("parameters") : json()},
      {"adapter", start.is_object() ? start.at("adapter") : adapterToJson(config.adapter, true)},
      {"setup_time", start.is_object() ? start.at("setup_time") : json()}};
  if (const FamilyUnit* unit = experiment.unitOf(child.job.trial)) {
    record["world"] = worldRecord(experiment.family->family, *unit);
  }
  const bool finished = WIFEXITED(status) && WEXITSTATUS(status) == 0 && done.is_object();
  for (const char* key :
       {"improvements", "first_solution", "final_cost", "progress", "counters", "planning_time"}) {
    record[key] = finished ? done.at(key) : json();
  }
  if (!finished) {
    record["improvements"] = json::array();
  }
  const bool overBudget =
      finished && done.at("planning_time").get<double>() > experiment.time + kOverrunGrace;
  std::string outcome;
  if (child.killed || overBudget) {
    outcome = "overran";
  } else if (!finished) {
    outcome = "crashed";
  } else {
    outcome = done.at("solved").get<bool>() ? "solved" : "unsolved";
  }
  record["status"] = outcome;
  record["wall_time"] = wall;
  // Where the time outside planning went: spawn -> the child's main (process start), setup,
  // and the child's report -> reaped (reporting and exit).
  const auto since = [&child](double monotonic) {
    return monotonic - std::chrono::duration<double>(child.spawned.time_since_epoch()).count();
  };
  json overhead = {
      {"total", finished ? json(wall - done.at("planning_time").get<double>()) : json()}};
  if (start.is_object() && start.contains("entered")) {
    overhead["process_start"] = since(start.at("entered").get<double>());
    overhead["setup"] =
        start.at("planning_starts").get<double>() - start.at("entered").get<double>();
  }
  if (finished && done.contains("reported")) {
    overhead["report_and_exit"] = wall - since(done.at("reported").get<double>());
  }
  record["overhead"] = overhead;
  record["peak_memory_kib"] = usage.ru_maxrss;
  if (WIFSIGNALED(status)) {
    record["exit"] = {{"signal", WTERMSIG(status)}, {"name", strsignal(WTERMSIG(status))}};
  } else {
    record["exit"] = {{"code", WIFEXITED(status) ? WEXITSTATUS(status) : -1}};
  }
  if (!child.err.empty()) {
    record["stderr"] = child.err.size() > kStderrTail
                           ? child.err.substr(child.err.size() - kStderrTail)
                           : child.err;
  }
  record["jobs"] = jobs;
  record["host"] = hostName();
  record["btit_version"] = versionString();
  return record;
}

}  // namespace

void validateInChild(const Experiment& experiment, const std::string& source) {
  int messages[2];
  makePipe(messages);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(messages[0]);
    int status = 0;
    std::string message;
    try {
      validateExperiment(experiment, source);
    } catch (const InputError& error) {
      message = error.what();
      status = 2;
    } catch (const std::exception& error) {
      message = error.what();
      status = 3;
    }
    if (!message.empty() && ::write(messages[1], message.data(), message.size()) < 0) {
      status = 3;
    }
    std::_Exit(status);
  }
  ::close(messages[1]);
  if (pid < 0) {
    ::close(messages[0]);
    throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  }
  std::string message;
  while (readAvailable(messages[0], message)) {
  }
  ::close(messages[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 2) {
    throw InputError(message);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("validating the experiment failed: " +
                             (message.empty() ? std::string("the check crashed") : message));
  }
}

namespace {

// The trials of the experiment that this run (its shard) must still do, in the runner's order;
// counts the shard's trials and those already finished in the results directory.
std::deque<PendingTrial> pendingTrials(const Experiment& experiment, const RunOptions& options,
                                       const ResultsDirectory& results, RunSummary& summary) {
  std::deque<PendingTrial> pending;
  for (long trial = 0; trial < experiment.trialsPerConfiguration(); ++trial) {
    for (std::size_t config = 0; config < experiment.configs.size(); ++config) {
      const long ordinal = trialOrdinal(trial, config, experiment.configs.size());
      if (!options.shard.contains(ordinal)) {
        continue;
      }
      ++summary.total;
      if (results.finished().count({experiment.configs[config].label, trial})) {
        ++summary.skipped;
        continue;
      }
      pending.push_back({config, trial, ordinal});
    }
  }
  return pending;
}

// SIGINT and SIGTERM set gStop while it lives (the run stops after its finished trials) and
// get their previous handlers back after; SIGPIPE is ignored (a closed progress pipe).
class StopSignals {
 public:
  StopSignals() {
    struct sigaction stop {};
    stop.sa_handler = onStop;
    sigemptyset(&stop.sa_mask);
    gStop = 0;
    ::sigaction(SIGINT, &stop, &previousInt_);
    ::sigaction(SIGTERM, &stop, &previousTerm_);
    ::signal(SIGPIPE, SIG_IGN);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &previousInt_, nullptr);
    ::sigaction(SIGTERM, &previousTerm_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
};

// Waits at most 20 ms for output of any running trial (a short timeout bounds how late a
// deadline or a bare exit is noticed).
void pollChildren(const std::list<Child>& running) {
  std::vector<pollfd> fds;
  for (const Child& child : running) {
    if (child.eventFd >= 0) {
      fds.push_back({child.eventFd, POLLIN, 0});
    }
    if (child.errFd >= 0) {
      fds.push_back({child.errFd, POLLIN, 0});
    }
  }
  ::poll(fds.data(), fds.size(), 20);
}

// Reads what the child wrote, kills it past its deadline, and reaps it when it has exited
// (status and usage then set): true once it is gone, with its pipes read to their end.
bool serviceChild(Child& child, double timeLimit, int& status, struct rusage& usage) {
  for (int* fd : {&child.eventFd, &child.errFd}) {
    if (*fd >= 0 && !readAvailable(*fd, fd == &child.eventFd ? child.events : child.err)) {
      ::close(*fd);
      *fd = -1;
    }
  }
  noteEvents(child, timeLimit);
  if (!child.killed && Clock::now() > child.deadline) {
    ::kill(child.pid, SIGKILL);
    child.killed = true;
  }
  // Both pipes at their end means the child is exiting: wait for it rather than poll again.
  const bool closing = child.eventFd < 0 && child.errFd < 0;
  const pid_t reaped = ::wait4(child.pid, &status, closing ? 0 : WNOHANG, &usage);
  if (reaped != child.pid) {
    return false;
  }
  child.reaped = Clock::now();
  // The child is gone: whatever it wrote is in the pipes, and they end here.
  for (int* fd : {&child.eventFd, &child.errFd}) {
    if (*fd < 0) {
      continue;
    }
    ::fcntl(*fd, F_SETFL, 0);
    readAvailable(*fd, fd == &child.eventFd ? child.events : child.err);
    ::close(*fd);
    *fd = -1;
  }
  return true;
}

// Interrupted: unfinished trials are not results (a resumed run redoes them); they are killed.
void killRunning(std::list<Child>& running) {
  for (Child& child : running) {
    ::kill(child.pid, SIGKILL);
    int status = 0;
    ::waitpid(child.pid, &status, 0);
    if (child.eventFd >= 0) {
      ::close(child.eventFd);
    }
    if (child.errFd >= 0) {
      ::close(child.errFd);
    }
  }
}

}  // namespace

RunSummary runExperiment(const Experiment& experiment, const RunOptions& options,
                         std::ostream& progress) {
  ResultsDirectory results(options.out, experiment.resolved);
  MachineRecord machine(options.out, options.shard, options.jobs);
  RunSummary summary;
  std::deque<PendingTrial> pending = pendingTrials(experiment, options, results, summary);
  const StopSignals signals;
  ProgressDisplay display(progress, summary.total, summary.skipped, options.progressBar);
  std::list<Child> running;
  while ((!pending.empty() || !running.empty()) && !gStop) {
    while (!pending.empty() && static_cast<long>(running.size()) < options.jobs && !gStop) {
      running.push_back(spawnTrial(experiment, pending.front()));
      pending.pop_front();
    }
    pollChildren(running);
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      struct rusage usage {};
      if (!serviceChild(*it, experiment.time, status, usage)) {
        ++it;
        continue;
      }
      // SIGINT or SIGTERM that reached a trial first (Ctrl-C signals the whole process group,
      // Slurm's scancel and time limit every process of the job) stops the run: the trial was
      // cut off, it did not crash, and is not a result.
      if (!it->killed && WIFSIGNALED(status) &&
          (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) {
        gStop = 1;
      }
      if (gStop) {
        it = running.erase(it);
        continue;
      }
      const json record = makeRecord(experiment, *it, status, usage, options.jobs);
      results.append(record);
      ++summary.ran;
      const std::string outcome = record.at("status").get<std::string>();
      if (outcome == "crashed" || outcome == "overran") {
        ++summary.failed;
      }
      display.trialFinished(record);
      it = running.erase(it);
    }
    display.tick();
  }
  if (gStop) {
    killRunning(running);
    summary.interrupted = true;
  }
  display.finish();
  machine.finish(summary.ran, summary.interrupted);
  return summary;
}

}  // namespace btit::runner
