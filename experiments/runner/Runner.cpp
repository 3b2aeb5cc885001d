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
#include <optional>
#include <stdexcept>
#include <variant>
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
// Set when the runner is continued after a stop (Ctrl-Z, SIGSTOP): the trials running then lost
// time they were measured for (the whole process group stops with Ctrl-Z), so none of them
// becomes a result.
volatile std::sig_atomic_t gContinued = 0;

void onStop(int) {
  gStop = 1;
}

void onContinue(int) {
  gContinued = 1;
}

// The runner retries a trial whose child failed for its environment (before planning started,
// or out of memory: the exit code below) once more alone, then stops: such a failure says
// nothing about the planner, so it must not become a result.
constexpr int kEnvironmentAttempts = 2;
// A trial suspended this often is not retried again (the run stops, nothing recorded for it).
constexpr int kSuspensionAttempts = 10;

struct PendingTrial {
  std::size_t config;
  long trial;
  long ordinal;
  int environmentFailures = 0;
  int suspensions = 0;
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
  // Stopped or continued while it ran (seen by wait4, or the runner itself was continued): the
  // trial is killed and run again.
  bool suspended = false;
};

// Why a trial could not be started: the error of the system call that failed (EMFILE, ENFILE,
// EAGAIN, ENOMEM: the runner waits for a running trial to end and tries again).
struct SpawnFailure {
  std::string call;
  int error = 0;
};

// " (the address-space limit is N KiB, ulimit -v)" when one is set, else "".
std::string memoryLimitText() {
  struct rlimit limit {};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    return " (the address-space limit is " + std::to_string(limit.rlim_cur / 1024) +
           " KiB, ulimit -v)";
  }
  return "";
}

// A pipe whose ends are numbered above the child's standard descriptors and its event
// descriptor, so that the child's dup2 never meets an fd already in place. False, with errno
// set, when the descriptors ran out.
bool makePipe(int ends[2]) {
  int raw[2];
  if (::pipe2(raw, O_CLOEXEC) != 0) {
    return false;
  }
  for (int k = 0; k < 2; ++k) {
    ends[k] = raw[k] > kTrialEventFd ? raw[k] : ::fcntl(raw[k], F_DUPFD_CLOEXEC, kTrialEventFd + 1);
  }
  const int error = errno;
  for (int k = 0; k < 2; ++k) {
    if (ends[k] != raw[k]) {
      ::close(raw[k]);
    }
  }
  if (ends[0] < 0 || ends[1] < 0) {
    for (int k = 0; k < 2; ++k) {
      if (ends[k] >= 0) ::close(ends[k]);
    }
    errno = error;
    return false;
  }
  return true;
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
  if (null < 0 || ::dup2(null, 0) < 0 || ::dup2(null, 1) < 0 || ::dup2(err, 2) < 0 ||
      ::dup2(events, kTrialEventFd) < 0) {
    // Descriptors ran out (the runner tells the user): say so on the stderr pipe.
    const std::string message =
        std::string("cannot set up the trial's descriptors: ") + std::strerror(errno) + "\n";
    [[maybe_unused]] const ssize_t written = ::write(err, message.data(), message.size());
    std::_Exit(kTrialEnvironmentExit);
  }
  ::closefrom(kTrialEventFd + 1);
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  ::signal(SIGPIPE, SIG_DFL);
  ::signal(SIGCONT, SIG_DFL);
  try {
    runTrialChild(experiment, job.config, job.trial, seed);
  } catch (const std::bad_alloc&) {
    // Out of memory (a limit such as ulimit -v, or the machine's): the environment's failure.
    const std::string message = "trial failed: out of memory" + memoryLimitText() + "\n";
    [[maybe_unused]] const ssize_t written = ::write(2, message.data(), message.size());
    std::_Exit(kTrialEnvironmentExit);
  } catch (const std::exception& error) {
    const std::string message = std::string("trial failed: ") + error.what() + "\n";
    // The exit status says it failed; the message is a courtesy, so a failed write is moot.
    [[maybe_unused]] const ssize_t written = ::write(2, message.data(), message.size());
    std::_Exit(3);
  }
}

// Starts the trial's child, or says which system call failed for want of a resource.
std::variant<Child, SpawnFailure> spawnTrial(const Experiment& experiment,
                                             const PendingTrial& job) {
  Child child;
  child.job = job;
  child.seed = trialPlace(experiment, job.config, job.trial).seed;
  int events[2];
  int err[2];
  if (!makePipe(events)) {
    return SpawnFailure{"pipe", errno};
  }
  if (!makePipe(err)) {
    const int error = errno;
    ::close(events[0]);
    ::close(events[1]);
    return SpawnFailure{"pipe", error};
  }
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
  const int forkError = errno;
  ::close(events[1]);
  ::close(err[1]);
  if (child.pid < 0) {
    ::close(events[0]);
    ::close(err[0]);
    return SpawnFailure{"fork", forkError};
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
  if (!makePipe(messages)) {
    throw InputError(std::string("cannot check the experiment in a child process: pipe: ") +
                     std::strerror(errno));
  }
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
    } catch (const std::bad_alloc&) {
      // The environment's limit, as for a trial (kTrialEnvironmentExit).
      message = source + ": out of memory while building the planner configurations once" +
                memoryLimitText();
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
    const int error = errno;
    ::close(messages[0]);
    throw InputError(std::string("cannot check the experiment in a child process: fork: ") +
                     std::strerror(error));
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

// The trials of the experiment that this run (its shard) must still do, in the runner's order,
// made one at a time: memory for a run is proportional to what it does, not to the number of
// trials it was told it might do (--trials 100000000 used to list them all first). Trials to
// run again (a suspended or failed child) come first.
class PendingTrials {
 public:
  PendingTrials(const Experiment& experiment, const Shard& shard, const std::set<TrialKey>& done)
      : experiment_(experiment),
        shard_(shard),
        done_(done),
        end_(experiment.trialsPerConfiguration() * static_cast<long>(experiment.configs.size())),
        next_(shard.index - 1) {}

  /// The next trial to run, or nothing when every trial of the shard has been handed out.
  std::optional<PendingTrial> next() {
    if (!again_.empty()) {
      const PendingTrial job = again_.front();
      again_.pop_front();
      return job;
    }
    const long configs = static_cast<long>(experiment_.configs.size());
    for (; next_ < end_; next_ += shard_.count) {
      const long trial = next_ / configs;
      const auto config = static_cast<std::size_t>(next_ % configs);
      if (!done_.count(TrialKey{experiment_.configs[config].label, trial})) {
        const PendingTrial job{config, trial, next_};
        next_ += shard_.count;
        return job;
      }
    }
    return std::nullopt;
  }
  /// Hands job out again, before any other.
  void again(const PendingTrial& job) { again_.push_back(job); }
  /// True when next() has nothing more.
  bool exhausted() const { return again_.empty() && next_ >= end_; }

  /// Trials of the experiment in the shard.
  long total() const {
    const long first = shard_.index - 1;
    return first < end_ ? (end_ - 1 - first) / shard_.count + 1 : 0;
  }
  /// Of those, already recorded.
  long recorded() const {
    long count = 0;
    for (std::size_t config = 0; config < experiment_.configs.size(); ++config) {
      const std::string& label = experiment_.configs[config].label;
      for (auto it = done_.lower_bound(TrialKey{label, 0});
           it != done_.end() && it->label == label &&
           it->trial < experiment_.trialsPerConfiguration();
           ++it) {
        count += shard_.contains(trialPlace(experiment_, config, it->trial).ordinal) ? 1 : 0;
      }
    }
    return count;
  }

 private:
  const Experiment& experiment_;
  const Shard& shard_;
  const std::set<TrialKey>& done_;
  long end_;
  long next_;
  std::deque<PendingTrial> again_;
};

// SIGINT and SIGTERM set gStop while it lives (the run stops after its finished trials),
// SIGCONT sets gContinued, and they get their previous handlers back after; SIGPIPE is ignored
// (a closed progress pipe).
class StopSignals {
 public:
  StopSignals() {
    struct sigaction stop {};
    stop.sa_handler = onStop;
    sigemptyset(&stop.sa_mask);
    gStop = 0;
    ::sigaction(SIGINT, &stop, &previousInt_);
    ::sigaction(SIGTERM, &stop, &previousTerm_);
    struct sigaction resumed {};
    resumed.sa_handler = onContinue;
    sigemptyset(&resumed.sa_mask);
    resumed.sa_flags = SA_RESTART;
    gContinued = 0;
    ::sigaction(SIGCONT, &resumed, &previousCont_);
    ::signal(SIGPIPE, SIG_IGN);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &previousInt_, nullptr);
    ::sigaction(SIGTERM, &previousTerm_, nullptr);
    ::sigaction(SIGCONT, &previousCont_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
  struct sigaction previousCont_ {};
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

// Reads what the child wrote, reaps it when it has exited (status and usage then set: true once
// it is gone, with its pipes read to their end), marks it suspended when it was stopped or
// continued, and kills it past its deadline (or at once when suspended: it is run again).
bool serviceChild(Child& child, double timeLimit, int& status, struct rusage& usage) {
  for (int* fd : {&child.eventFd, &child.errFd}) {
    if (*fd >= 0 && !readAvailable(*fd, fd == &child.eventFd ? child.events : child.err)) {
      ::close(*fd);
      *fd = -1;
    }
  }
  noteEvents(child, timeLimit);
  // Both pipes at their end means the child is exiting: wait for it rather than poll again.
  const bool closing = child.eventFd < 0 && child.errFd < 0;
  for (;;) {
    const pid_t reaped =
        ::wait4(child.pid, &status, (closing ? 0 : WNOHANG) | WUNTRACED | WCONTINUED, &usage);
    if (reaped == child.pid && (WIFSTOPPED(status) || WIFCONTINUED(status))) {
      child.suspended = true;
      ::kill(child.pid, SIGKILL);
      child.killed = true;
      continue;
    }
    if (reaped == child.pid) {
      break;
    }
    // Checked only while it runs: a child that ended in time is never killed as overrunning.
    if (!child.killed && Clock::now() > child.deadline) {
      ::kill(child.pid, SIGKILL);
      child.killed = true;
    }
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
  running.clear();
}

}  // namespace

namespace {

bool isShortage(int error) {
  return error == EMFILE || error == ENFILE || error == EAGAIN || error == ENOMEM;
}

// "the limit of open files is 64 (ulimit -n)" when descriptors ran out, else "".
std::string limitText(int error) {
  struct rlimit limit {};
  if ((error == EMFILE || error == ENFILE) && ::getrlimit(RLIMIT_NOFILE, &limit) == 0) {
    return "; the limit of open files is " + std::to_string(limit.rlim_cur) + " (ulimit -n)";
  }
  if (error == EAGAIN && ::getrlimit(RLIMIT_NPROC, &limit) == 0 &&
      limit.rlim_cur != RLIM_INFINITY) {
    return "; the limit of processes is " + std::to_string(limit.rlim_cur) + " (ulimit -u)";
  }
  return "";
}

std::string trialName(const Experiment& experiment, const PendingTrial& job) {
  return "trial " + std::to_string(job.trial) + " of '" + experiment.configs[job.config].label +
         "'";
}

// Why a child that did not become a result failed: its exit and the last line it wrote.
std::string failureText(const Child& child, int status) {
  std::string text;
  if (child.killed && !child.started) {
    text = "its setup did not end within " + std::to_string(static_cast<int>(kSetupLimit)) + " s";
  } else if (WIFSIGNALED(status)) {
    text = std::string("killed by ") + strsignal(WTERMSIG(status));
  } else {
    text = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
  std::string err = child.err;
  while (!err.empty() && err.back() == '\n') err.pop_back();
  const auto newline = err.rfind('\n');
  err = newline == std::string::npos ? err : err.substr(newline + 1);
  if (!err.empty()) {
    text += " (" + (err.size() > 300 ? err.substr(err.size() - 300) : err) + ")";
  }
  return text;
}

// The "done" event's suspended flag: the child saw itself continued after a stop.
bool reportedSuspension(const Child& child) {
  const json done = parseEvent(child.events, "done");
  return done.is_object() && done.value("suspended", false);
}

}  // namespace

RunSummary runExperiment(const Experiment& experiment, const RunOptions& options,
                         std::ostream& progress) {
  ResultsDirectory results(options.out, experiment);
  for (const auto& note : results.notes()) {
    progress << "btit run: " << note << "\n";
  }
  MachineRecord machine(options.out, options.shard, options.jobs);
  RunSummary summary;
  PendingTrials pending(experiment, options.shard, results.finished());
  summary.total = pending.total();
  summary.skipped = pending.recorded();
  const StopSignals signals;
  ProgressDisplay display(progress, summary.total, summary.skipped, options.progressBar);
  std::list<Child> running;
  long limit = options.jobs;  // lowered when the machine runs short of descriptors or memory
  // Stops the run for its environment: the trials running are killed (not recorded; a resumed
  // run does them), what is recorded stays.
  const auto stop = [&](const std::string& why) {
    killRunning(running);
    display.finish();
    throw InputError(why + "; nothing was recorded for it, and the " +
                     std::to_string(results.finished().size()) +
                     " trials recorded are kept: run the same command again to resume");
  };
  const auto lowerLimit = [&](long to, const std::string& why) {
    if (to < limit) {
      limit = std::max(1L, to);
      progress << "btit run: " << why << "; running " << limit << " trial"
               << (limit == 1 ? "" : "s") << " at a time from now on\n";
    }
  };
  try {
    while (!gStop && (!pending.exhausted() || !running.empty())) {
      if (gContinued) {
        // The runner was stopped: the running trials' clocks ran on without it (and without
        // them, with Ctrl-Z), so they are run again rather than recorded.
        gContinued = 0;
        for (Child& child : running) {
          child.suspended = true;
          ::kill(child.pid, SIGKILL);
          child.killed = true;
        }
      }
      while (static_cast<long>(running.size()) < limit && !gStop) {
        const std::optional<PendingTrial> job = pending.next();
        if (!job) {
          break;
        }
        auto spawned = spawnTrial(experiment, *job);
        if (const auto* failure = std::get_if<SpawnFailure>(&spawned)) {
          pending.again(*job);
          const std::string why = "cannot start " + trialName(experiment, *job) + ": " +
                                  failure->call + ": " + std::strerror(failure->error) +
                                  limitText(failure->error);
          if (!isShortage(failure->error) || running.empty()) {
            stop(why);
          }
          lowerLimit(static_cast<long>(running.size()), why);
          break;
        }
        running.push_back(std::move(std::get<Child>(spawned)));
      }
      pollChildren(running);
      for (auto it = running.begin(); it != running.end();) {
        int status = 0;
        struct rusage usage {};
        if (!serviceChild(*it, experiment.time, status, usage)) {
          ++it;
          continue;
        }
        Child child = std::move(*it);
        it = running.erase(it);
        // SIGINT or SIGTERM that reached a trial first (Ctrl-C signals the whole process
        // group, Slurm's scancel and time limit every process of the job) stops the run: the
        // trial was cut off, it did not crash, and is not a result.
        if (!child.killed && WIFSIGNALED(status) &&
            (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) {
          gStop = 1;
        }
        if (gStop) {
          continue;
        }
        PendingTrial job = child.job;
        if (child.suspended || reportedSuspension(child)) {
          if (++job.suspensions >= kSuspensionAttempts) {
            stop(trialName(experiment, job) + " was suspended (stopped and continued) " +
                 std::to_string(job.suspensions) + " times while it ran");
          }
          pending.again(job);
          continue;
        }
        const bool environment =
            !child.started || (WIFEXITED(status) && WEXITSTATUS(status) == kTrialEnvironmentExit);
        if (environment) {
          const std::string why = trialName(experiment, job) + " failed " +
                                  (child.started ? "for its environment" : "before planning") +
                                  ": " + failureText(child, status);
          if (++job.environmentFailures >= kEnvironmentAttempts) {
            stop(why + ", again when it ran alone");
          }
          lowerLimit(1, why + " (not recorded; it runs again)");
          pending.again(job);
          continue;
        }
        const json record = makeRecord(experiment, child, status, usage, options.jobs);
        results.append(record);
        ++summary.ran;
        const std::string outcome = record.at("status").get<std::string>();
        if (outcome == "crashed" || outcome == "overran") {
          ++summary.failed;
        }
        display.trialFinished(record);
      }
      display.tick();
    }
  } catch (...) {
    killRunning(running);
    throw;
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
