// Search microbenchmarks of BTIT* (Google Benchmark): termination checks at open-list sizes
// 1e2..1e6, one vertex expansion and each of its parts on the DI and quadrotor labs, neighbour
// queries with OMPL's structures side by side, and BTIT*'s time per batch against the samples.
// Names (stable, for comparisons across versions):
//   Termination/<policy>/<open size>       one loop iteration's termination work, lab_dir data
//   TerminationLq/<policy>/<open size>     the same from lab_lq data
//   Expansion/<system>/<samples>           neighbours (r-disc) + steering + validation + queue
//   Expansion/<part>/<system>/<samples>    part: neighbours-rdisc, neighbours-knn, steering,
//                                          validation, queue
//   Neighbours/<structure>/<query>/<system>/<samples>   structure: gnat (btit's), gnat-safe,
//                                          sqrt-approx, linear; query: rdisc, knn
//   InSitu/<system>/<policy>/<samples>     a later batch's search, the policy's hooks timed
//   Scaling/<system>/<samples>             one BTIT* batch of that many samples (ms), r-disc;
//                                          mean over sampler seeds 1-3
//   Scaling/<system>-knn/<samples>         the same with k-nearest connections
//   RunBatches/<system>[-knn]/<samples>    the batches of one BTIT* run (200 samples per batch on
//                                          lab_dir, 300 on lab_lq, as experiments/paper) once
//                                          its graph holds that many samples (ms per batch)
// system: di = environments/worlds/lab_dir.problem.json, lq = lab_lq.problem.json.
// Run: build/bin/bench_search [--benchmark_filter=^Termination/] [--benchmark_min_time=0.5]
// analysis/bench_report.py runs it and writes experiments/bench/README.md.
#include <benchmark/benchmark.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsGNAT.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "algorithms/PlannerRegistry.h"
#include "algorithms/Problem.h"
#include "algorithms/btitstar/BidirectionalSearch.h"
#include "algorithms/btitstar/TerminationPolicy.h"
#include "algorithms/kinodynamic/KinodynamicSetup.h"
#include "algorithms/planners/BTITstar.h"
#include "common/Text.h"
#include "experiments/bench/LabGraph.h"
#include "experiments/bench/TerminationBench.h"

namespace {

using btit::bench::LabGraph;
using btit::bench::LabGraphOptions;
using btit::btitstar::Direction;
using btit::btitstar::VertexId;

const char* problemOf(const std::string& system) {
  return system == "di" ? "environments/worlds/lab_dir.problem.json"
                        : "environments/worlds/lab_lq.problem.json";
}

constexpr std::uint32_t kSeed = 1;

/// Per-iteration time of a counter: "seconds per item" when reported.
benchmark::Counter perItem(double items) {
  return benchmark::Counter(items, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// ---------------------------------------------------------------------------------------------
// Termination checks.

/// The workload of the last size asked for (consecutive benchmarks share it; one at a time
/// keeps the 1e6 tables from piling up).
btit::bench::TerminationWorkload& workload(const std::string& lab, std::size_t openSize) {
  static std::map<std::string, btit::bench::RecordedSearch> recorded;
  static std::tuple<std::string, std::size_t> key;
  static std::unique_ptr<btit::bench::TerminationWorkload> current;
  if (!recorded.count(lab)) {
    recorded[lab] = btit::bench::loadRecordedSearch(
        btit::bench::sourcePath("experiments/bench/data/" + lab + ".open.json"));
  }
  if (!current || key != std::make_tuple(lab, openSize)) {
    current.reset();
    current = std::make_unique<btit::bench::TerminationWorkload>(recorded[lab], openSize, 7);
    key = {lab, openSize};
  }
  return *current;
}

void benchTermination(benchmark::State& state, std::string lab, std::string policyName,
                      std::size_t openSize) {
  btit::bench::TerminationWorkload& work = workload(lab, openSize);
  const auto policy = btit::bench::makeBenchPolicy(policyName);
  work.reset(*policy);
  std::size_t t = 0;
  std::int64_t stops = 0;
  for (auto _ : state) {
    if (t == work.steps()) {
      state.PauseTiming();
      work.reset(*policy);
      t = 0;
      state.ResumeTiming();
    }
    stops += work.step(*policy, t++);
  }
  benchmark::DoNotOptimize(stops);
  state.counters["open"] = static_cast<double>(openSize);
  state.counters["successors"] = work.successorsPerStep();
  // Two checks per iteration (before and after the expansion).
  state.counters["per_check"] = perItem(2.0 * static_cast<double>(state.iterations()));
}

// ---------------------------------------------------------------------------------------------
// Lab graphs, expansions, neighbour queries.

LabGraph& labGraph(const std::string& system, unsigned int samples) {
  static std::map<std::pair<std::string, unsigned int>, std::unique_ptr<LabGraph>> graphs;
  auto& graph = graphs[{system, samples}];
  if (!graph) {
    LabGraphOptions options;
    options.problem = problemOf(system);
    options.samples = samples;
    options.seed = kSeed;
    graph = std::make_unique<LabGraph>(options);
  }
  return *graph;
}

/// Vertices to expand, in a fixed random order (samples only: the roots are special).
std::vector<VertexId> expansionOrder(const LabGraph& graph, std::size_t count) {
  std::mt19937 random(11);
  std::uniform_int_distribution<VertexId> vertex(2, static_cast<VertexId>(graph.vertexCount() - 1));
  std::vector<VertexId> order(count);
  for (VertexId& v : order) v = vertex(random);
  return order;
}

/// The search's queue entry and order (BidirectionalSearch: key, smaller g, smaller h, FIFO).
struct QueueEntry {
  double key;
  double g;
  double h;
  std::uint64_t order;
  VertexId vertex;
};
struct LaterEntry {
  bool operator()(const QueueEntry& a, const QueueEntry& b) const {
    if (a.key != b.key) return a.key > b.key;
    if (a.g != b.g) return a.g > b.g;
    if (a.h != b.h) return a.h > b.h;
    return a.order > b.order;
  }
};
using SearchQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, LaterEntry>;

/// A queue of the size a search over the graph holds halfway (a quarter of the vertices).
SearchQueue filledQueue(const LabGraph& graph, std::uint64_t& order) {
  SearchQueue queue;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> g(0.0, graph.heuristic(Direction::Forward, 0));
  for (std::size_t i = 0; i < graph.vertexCount() / 4 + 1; ++i) {
    const VertexId v = static_cast<VertexId>(2 + i % (graph.vertexCount() - 2));
    const double gv = g(random);
    const double h = graph.heuristic(Direction::Forward, v);
    queue.push({gv + std::max(h, gv), gv, h, order++, v});
  }
  return queue;
}

enum class Part { Whole, NeighboursRdisc, NeighboursKnn, Steering, Validation, Queue };

void benchExpansion(benchmark::State& state, std::string system, unsigned int samples, Part part) {
  LabGraph& graph = labGraph(system, samples);
  const std::vector<VertexId> order = expansionOrder(graph, 64);
  std::vector<std::vector<VertexId>> near(order.size());
  std::vector<std::vector<double>> costs(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    graph.nearR(order[i], near[i]);
    if (part == Part::Queue) {
      for (VertexId y : near[i]) costs[i].push_back(graph.steer(order[i], y));
    }
  }
  std::uint64_t fifo = 0;
  SearchQueue queue = filledQueue(graph, fifo);
  const std::size_t queueSize = queue.size();
  std::vector<VertexId> found;
  std::size_t i = 0;
  double arcs = 0.0;
  double valid = 0.0;
  for (auto _ : state) {
    const VertexId x = order[i];
    const double gx = 0.0;  // a fresh search: every arc improves g
    switch (part) {
      case Part::Whole: {
        graph.nearR(x, found);
        for (VertexId y : found) {
          const double c = graph.steer(x, y);
          if (graph.validate(x, y)) {
            const double h = graph.heuristic(Direction::Forward, y);
            queue.push({gx + c + std::max(h, gx + c), gx + c, h, fifo++, y});
            valid += 1.0;
          }
        }
        arcs += static_cast<double>(found.size());
        while (queue.size() > queueSize) queue.pop();
        break;
      }
      case Part::NeighboursRdisc:
        graph.nearR(x, found);
        arcs += static_cast<double>(found.size());
        break;
      case Part::NeighboursKnn:
        graph.nearK(x, found);
        arcs += static_cast<double>(found.size());
        break;
      case Part::Steering:
        for (VertexId y : near[i]) benchmark::DoNotOptimize(graph.steer(x, y));
        arcs += static_cast<double>(near[i].size());
        break;
      case Part::Validation:
        for (VertexId y : near[i]) valid += graph.validate(x, y) ? 1.0 : 0.0;
        arcs += static_cast<double>(near[i].size());
        break;
      case Part::Queue:
        for (std::size_t k = 0; k < near[i].size(); ++k) {
          const VertexId y = near[i][k];
          const double c = costs[i][k];
          const double h = graph.heuristic(Direction::Forward, y);
          queue.push({gx + c + std::max(h, gx + c), gx + c, h, fifo++, y});
        }
        arcs += static_cast<double>(near[i].size());
        // The search pops what it expands; pops keep the queue at its size (and cost log n).
        while (queue.size() > queueSize) queue.pop();
        break;
    }
    i = (i + 1) % order.size();
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["arcs"] = arcs / iterations;
  if (part == Part::Whole || part == Part::Validation) {
    state.counters["valid_share"] = arcs > 0.0 ? valid / arcs : 0.0;
  }
  if (part != Part::NeighboursRdisc && part != Part::NeighboursKnn) {
    state.counters["per_arc"] = perItem(arcs);
  }
  state.counters["radius"] = graph.radius();
}

std::shared_ptr<ompl::NearestNeighbors<VertexId>> makeStructure(const std::string& name) {
  if (name == "gnat") return std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<VertexId>>();
  if (name == "gnat-safe") return std::make_shared<ompl::NearestNeighborsGNAT<VertexId>>();
  if (name == "sqrt-approx") return std::make_shared<ompl::NearestNeighborsSqrtApprox<VertexId>>();
  return std::make_shared<ompl::NearestNeighborsLinear<VertexId>>();
}

void benchNeighbours(benchmark::State& state, std::string structure, bool knn, std::string system,
                     unsigned int samples) {
  LabGraph& graph = labGraph(system, samples);
  static std::map<std::tuple<std::string, std::string, unsigned int>,
                  std::shared_ptr<ompl::NearestNeighbors<VertexId>>>
      built;
  auto& nn = built[{structure, system, samples}];
  if (!nn) {
    nn = makeStructure(structure);
    const LabGraph* g = &graph;
    nn->setDistanceFunction([g](const VertexId& a, const VertexId& b) {
      return g->setup().spaceInformation()->distance(g->state(a), g->state(b));
    });
    std::vector<VertexId> ids(graph.vertexCount());
    for (std::size_t v = 0; v < ids.size(); ++v) ids[v] = static_cast<VertexId>(v);
    nn->add(ids);
  }
  const std::vector<VertexId> order = expansionOrder(graph, 256);
  std::vector<VertexId> found;
  std::size_t i = 0;
  double total = 0.0;
  for (auto _ : state) {
    if (knn) {
      nn->nearestK(order[i], graph.k() + 1, found);
    } else {
      nn->nearestR(order[i], graph.radius(), found);
    }
    total += static_cast<double>(found.size());
    i = (i + 1) % order.size();
  }
  state.counters["found"] = total / static_cast<double>(state.iterations());
}

// ---------------------------------------------------------------------------------------------
// In-situ: the policy's hooks timed inside a real search.

/// Forwards every hook to a policy and adds the time spent in it (steady_clock around each
/// call, as BTIT*'s own in-situ measurement does; the clock reads are included, so the share
/// is an upper bound).
class TimedPolicy : public btit::btitstar::TerminationPolicy {
 public:
  explicit TimedPolicy(std::unique_ptr<btit::btitstar::TerminationPolicy> inner)
      : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  bool isSound() const override { return inner_->isSound(); }
  bool permitsPruning() const override { return inner_->permitsPruning(); }
  bool recordsPrunedSuccessors() const override { return inner_->recordsPrunedSuccessors(); }
  void begin(const btit::btitstar::SearchState& s) override {
    timed([&] { inner_->begin(s); });
  }
  void onQueued(const btit::btitstar::SearchState& s, Direction d, VertexId v) override {
    timed([&] { inner_->onQueued(s, d, v); });
  }
  std::optional<btit::btitstar::StopReason> beforeExpansion(
      const btit::btitstar::SearchState& s, const btit::btitstar::SideChoice& c) override {
    std::optional<btit::btitstar::StopReason> r;
    timed([&] { r = inner_->beforeExpansion(s, c); });
    return r;
  }
  void onExpansionStart(const btit::btitstar::SearchState& s, Direction d, VertexId x) override {
    timed([&] { inner_->onExpansionStart(s, d, x); });
  }
  void onSuccessor(const btit::btitstar::SearchState& s, Direction d, VertexId x, VertexId y,
                   bool queued) override {
    timed([&] { inner_->onSuccessor(s, d, x, y, queued); });
  }
  bool onMeeting(const btit::btitstar::SearchState& s, Direction d, VertexId x, VertexId y,
                 double cost, bool improving) override {
    bool r = false;
    timed([&] { r = inner_->onMeeting(s, d, x, y, cost, improving); });
    return r;
  }
  std::optional<btit::btitstar::StopReason> afterExpansion(const btit::btitstar::SearchState& s,
                                                           Direction d, VertexId x) override {
    std::optional<btit::btitstar::StopReason> r;
    timed([&] { r = inner_->afterExpansion(s, d, x); });
    return r;
  }
  /// Seconds spent in the hooks so far.
  double seconds() const { return seconds_; }

 private:
  template <typename F>
  void timed(F&& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::unique_ptr<btit::btitstar::TerminationPolicy> inner_;
  double seconds_ = 0.0;
};

/// One BTIT* batch search as the planner runs a later batch: C0 from a search over half the
/// samples, then a search over all of them with cold edge caches (every steering cost and edge
/// check is paid, as when the planner first sees those edges), the policy's hooks timed.
void benchInSitu(benchmark::State& state, std::string system, std::string policyName,
                 unsigned int samples) {
  LabGraph& half = labGraph(system, samples / 2);
  LabGraph& graph = labGraph(system, samples);
  btit::btitstar::SearchOptions options;
  half.clearCaches();
  options.termination = "meet-safe";
  const double c0 = btit::btitstar::BidirectionalSearch(half, options).run().cost;
  options.initialIncumbent = c0;
  double hooks = 0.0;
  double search = 0.0;
  std::size_t checks = 0;
  std::size_t expansions = 0;
  for (auto _ : state) {
    graph.clearCaches();
    auto timedPolicy = std::make_unique<TimedPolicy>(btit::bench::makeBenchPolicy(policyName));
    TimedPolicy* timer = timedPolicy.get();
    btit::btitstar::BidirectionalSearch run(graph, options, std::move(timedPolicy));
    const auto start = std::chrono::steady_clock::now();
    const auto result = run.run();
    search += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    hooks += timer->seconds();
    checks += result.terminationChecks;
    expansions += result.totalExpansions();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["c0"] = c0;
  state.counters["hook_share"] = search > 0.0 ? hooks / search : 0.0;
  state.counters["hook_seconds"] = hooks / n;
  state.counters["checks_per_expansion"] =
      expansions > 0 ? static_cast<double>(checks) / static_cast<double>(expansions) : 0.0;
  state.counters["expansions"] = static_cast<double>(expansions) / n;
}

// ---------------------------------------------------------------------------------------------
// Time per batch.

// Seeds of the scaling runs: one seed decides whether the one batch connects start and goal, which
// changes the work by a large factor, so each size is the mean over these.
constexpr std::uint32_t kScalingSeeds = 3;

void benchScaling(benchmark::State& state, std::string system, std::string connection,
                  unsigned int samples) {
  std::uint32_t seed = kSeed;
  double expansions = 0.0, edges = 0.0, steering = 0.0, solved = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    btit::algorithms::kinodynamic::AdapterOptions options;
    options.sampler.seed = seed++;
    btit::algorithms::kinodynamic::KinodynamicSetup setup(
        btit::algorithms::loadProblem(btit::bench::sourcePath(problemOf(system))), options);
    const auto planner =
        btit::algorithms::makePlanner("btitstar", setup.spaceInformation(),
                                      {{"samples_per_batch", std::to_string(samples)},
                                       {"max_batches", "1"},
                                       {"connection", connection}});
    planner->setProblemDefinition(setup.problemDefinition());
    planner->setup();
    state.ResumeTiming();
    planner->solve(ompl::base::PlannerTerminationCondition([] { return false; }));
    state.PauseTiming();
    const auto properties = planner->getPlannerProgressProperties();
    const auto read = [&](const std::string& name) {
      const auto it = properties.find(name);
      return it == properties.end() ? 0.0 : std::stod(it->second());
    };
    expansions += read("vertex expansions INTEGER");
    edges += read("edges evaluated INTEGER");
    steering += read("steering evaluations INTEGER");
    solved += std::isfinite(read("best cost DOUBLE")) ? 1.0 : 0.0;
    state.ResumeTiming();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["expansions"] = expansions / n;
  state.counters["edges"] = edges / n;
  state.counters["steering"] = steering / n;
  state.counters["solved"] = solved / n;  // share of the seeds whose batch found a solution
}

// Time per batch inside a run: BTIT* as the paper's experiments run it (experiments/paper: 200
// samples per batch on lab_dir, 300 on lab_lq, the other parameters at their defaults), batch
// after batch on one growing graph (persistent trees re-walked, informed samples, pruning), so the
// time of a batch is measured against the samples the graph holds when it runs. The batches until
// the graph holds `samples` are not timed; each iteration then times one more batch (pruning,
// sampling and the search). A run that stops adding batches (the solution at its lower bound) or
// never reaches the size ends with an error naming where it stopped, not with a wrong row.
constexpr std::uint32_t kRunBatchesTimed = 3;

unsigned int runBatchSize(const std::string& system) {
  return system == "di" ? 200u : 300u;
}

void benchRunBatches(benchmark::State& state, std::string system, std::string connection,
                     unsigned int samples) {
  btit::algorithms::kinodynamic::AdapterOptions options;
  options.sampler.seed = kSeed;
  btit::algorithms::kinodynamic::KinodynamicSetup setup(
      btit::algorithms::loadProblem(btit::bench::sourcePath(problemOf(system))), options);
  const unsigned int perBatch = runBatchSize(system);
  const auto planner = btit::algorithms::makePlanner(
      "btitstar", setup.spaceInformation(),
      {{"samples_per_batch", std::to_string(perBatch)}, {"connection", connection}});
  planner->setProblemDefinition(setup.problemDefinition());
  planner->setup();
  const auto properties = planner->getPlannerProgressProperties();
  const auto read = [&](const std::string& name) { return std::stod(properties.at(name)()); };
  const auto* btit = dynamic_cast<const btit::planners::BTITstar*>(planner.get());
  if (btit == nullptr) {
    state.SkipWithError("the registry's btitstar is not btit::planners::BTITstar");
    return;
  }
  // The samples in the graph: live vertices without the two roots (pruned ones are gone).
  const auto graphSize = [&] { return static_cast<double>(btit->liveVertexCount()) - 2.0; };
  const ompl::base::PlannerTerminationCondition never([] { return false; });
  // One more batch: max_batches is read at every turn of solve()'s batch loop.
  const auto oneBatch = [&] {
    const double before = read("batches INTEGER");
    planner->params().setParam("max_batches", std::to_string(static_cast<long>(before) + 1));
    planner->solve(never);
    return read("batches INTEGER") > before;
  };
  // Pruning can hold the graph below a size for a while, not for ever: give up after 4x the
  // batches that many samples take without pruning.
  const double cap = 4.0 * samples / perBatch + 10.0;
  while (graphSize() < samples) {
    if (!oneBatch() || read("batches INTEGER") >= cap) {
      state.SkipWithError(("the run stopped with " + std::to_string(graphSize()) +
                           " samples in its graph after " + properties.at("batches INTEGER")() +
                           " batches")
                              .c_str());
      return;
    }
  }
  const double expansions0 = read("vertex expansions INTEGER");
  const double steering0 = read("steering evaluations INTEGER");
  const double first = read("batches INTEGER") + 1;
  double graphSamples = 0.0;
  bool progressed = true;
  for (auto _ : state) {
    progressed = oneBatch() && progressed;
    state.PauseTiming();
    graphSamples += graphSize();
    state.ResumeTiming();
  }
  if (!progressed) {
    state.SkipWithError("a timed solve() added no batch (the solution reached its lower bound)");
    return;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["samples"] = graphSamples / n;  // the graph's samples after each timed batch
  state.counters["batch"] = first;               // the first timed batch (1 = the first batch)
  state.counters["expansions"] = (read("vertex expansions INTEGER") - expansions0) / n;
  state.counters["steering"] = (read("steering evaluations INTEGER") - steering0) / n;
  state.counters["solved"] = std::isfinite(read("best cost DOUBLE")) ? 1.0 : 0.0;
}

// Every registered termination policy (a policy added to the registry is benchmarked too), and
// mm-naive, MM's rule by scanning the open lists, for comparison with mm's heaps.
std::vector<std::string> benchPolicies() {
  std::vector<std::string> policies = btit::btitstar::terminationPolicyNames();
  policies.push_back("mm-naive");
  return policies;
}

void registerAll() {
  const std::vector<std::string> policies = benchPolicies();
  for (const char* lab : {"lab_dir", "lab_lq"}) {
    const std::string family = std::string(lab) == "lab_dir" ? "Termination/" : "TerminationLq/";
    for (std::size_t size : {100, 1000, 10000, 100000, 1000000}) {
      for (const std::string& policy : policies) {
        const std::string name = family + policy + "/" + std::to_string(size);
        benchmark::RegisterBenchmark(name.c_str(), benchTermination, lab, policy, size);
      }
    }
  }
  const std::vector<std::pair<std::string, Part>> parts = {
      {"neighbours-rdisc", Part::NeighboursRdisc},
      {"neighbours-knn", Part::NeighboursKnn},
      {"steering", Part::Steering},
      {"validation", Part::Validation},
      {"queue", Part::Queue}};
  for (const char* system : {"di", "lq"}) {
    for (unsigned int samples : {100u, 1000u, 10000u}) {
      const std::string suffix = std::string(system) + "/" + std::to_string(samples);
      benchmark::RegisterBenchmark(("Expansion/" + suffix).c_str(), benchExpansion, system, samples,
                                   Part::Whole)
          ->Unit(benchmark::kMicrosecond);
      for (const auto& [name, part] : parts) {
        benchmark::RegisterBenchmark(("Expansion/" + name + "/" + suffix).c_str(), benchExpansion,
                                     system, samples, part)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const char* system : {"di", "lq"}) {
    for (unsigned int samples : {1000u, 10000u, 100000u}) {
      for (const char* structure : {"gnat", "gnat-safe", "sqrt-approx", "linear"}) {
        for (bool knn : {false, true}) {
          const std::string name = std::string("Neighbours/") + structure + "/" +
                                   (knn ? "knn/" : "rdisc/") + system + "/" +
                                   std::to_string(samples);
          benchmark::RegisterBenchmark(name.c_str(), benchNeighbours, structure, knn, system,
                                       samples)
              ->Unit(benchmark::kMicrosecond);
        }
      }
    }
  }
  for (const auto& [system, samples] :
       std::vector<std::pair<std::string, unsigned int>>{{"di", 2000}, {"lq", 1000}}) {
    for (const std::string& policy : policies) {
      if (policy == "exhaustive") continue;  // no condition to time in a real search
      const std::string name = "InSitu/" + system + "/" + policy + "/" + std::to_string(samples);
      benchmark::RegisterBenchmark(name.c_str(), benchInSitu, system, policy, samples)
          ->Iterations(2)
          ->Unit(benchmark::kMillisecond);
    }
  }
  // Scaling/<system>/<samples>: BTIT*'s defaults (r-disc); Scaling/<system>-knn/<samples>: the
  // same with k-nearest connections. One iteration per seed: the time is the seeds' mean.
  for (const char* system : {"di", "lq"}) {
    for (const char* connection : {"r-disc", "k-nearest"}) {
      const std::string label =
          std::string(system) + (std::string(connection) == "k-nearest" ? "-knn" : "");
      for (unsigned int samples : {100u, 300u, 1000u, 3000u, 10000u}) {
        const std::string name = "Scaling/" + label + "/" + std::to_string(samples);
        benchmark::RegisterBenchmark(name.c_str(), benchScaling, system, connection, samples)
            ->Iterations(kScalingSeeds)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  // RunBatches/<system>[-knn]/<samples>: one run's batches at that graph size (seed 1), three
  // consecutive batches timed.
  for (const char* system : {"di", "lq"}) {
    for (const char* connection : {"r-disc", "k-nearest"}) {
      const std::string label =
          std::string(system) + (std::string(connection) == "k-nearest" ? "-knn" : "");
      for (unsigned int samples : {300u, 1000u, 3000u, 10000u}) {
        const std::string name = "RunBatches/" + label + "/" + std::to_string(samples);
        benchmark::RegisterBenchmark(name.c_str(), benchRunBatches, system, connection, samples)
            ->Iterations(kRunBatchesTimed)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(kSeed);
  registerAll();
  // The registry's order, for analysis/bench_report.py's tables (it keeps no list of policies).
  benchmark::AddCustomContext("termination_policies",
                              btit::joined(btit::btitstar::terminationPolicyNames(), ","));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
