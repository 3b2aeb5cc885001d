// btit_theorem1: measures Theorem 1 of the BTIT* paper ("when the termination condition is
// triggered, BTIT* returns the least-cost solution in G_q") on random kinodynamic RGGs: each
// termination policy against a Dijkstra oracle on the same graph.
//
// Instance: the problem's start and goal (environments/worlds/wall_gap_*.problem.json) plus
// collision-free states drawn uniformly (60-150 for the double integrator, 150-300 for the
// quadrotor; positions in the world's bounds, the other coordinates in the system's, or their
// central share --spread); arcs both ways between each state and its k nearest states
// (Euclidean over the full state vector), costed by the exact directed steering cost c*(x, y);
// heuristics h_F(v) = c*(v, goal), h_B(v) = c*(start, v), consistent by the triangle inequality; an
// arc is invalid when one of 20 states along its trajectory collides or leaves the state bounds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "algorithms/btitstar/BidirectionalSearch.h"
#include "algorithms/btitstar/MeetTermination.h"
#include "common/Error.h"
#include "common/ShortestPaths.h"
#include "dynamics/LtiSystem.h"
#include "dynamics/Steering.h"
#include "environments/CollisionChecker.h"
#include "environments/World.h"
#include "experiments/cli/Parse.h"

namespace {

using btit::describeInput;
using btit::InputError;
using namespace btit::btitstar;

constexpr int kCheckedStatesPerEdge = 20;

struct Settings {
  int instances = 1000;
  std::vector<std::string> systems{"double_integrator_2d", "linearized_quadrotor"};
  std::string worlds = BTIT_SOURCE_DIR "/environments/worlds";
  std::uint64_t seed = 1;
  // Instance parameters; 0 takes the system's default (Setup).
  int minStates = 0;
  int maxStates = 0;
  double degree = 0.0;  // k of the k-nearest connection
  double spread = 0.0;  // share of the non-position bounds that samples are drawn from
  bool heuristicUpdate = true;
  bool ablation = false;
  // The batch options of the search (issue 10); the defaults are the search's.
  TreeReuse treeReuse = TreeReuse::Restart;
  EdgeEvaluation edgeEvaluation = EdgeEvaluation::Eager;
  double inflation = 1.0;
  LazyRecovery lazyRecovery = LazyRecovery::Repair;
  // --json FILE: the tables also as JSON, for analysis/report.py ("" writes none).
  std::string json;
};

// Start, goal and world of one system: those of environments/worlds/wall_gap_{di,lq}.problem.json.
// The per-system instance parameters are the defaults of --min-states, --max-states, --degree
// and --spread: in 10D, 60-150 uniform states almost never connect start and goal (trajectories
// between random attitudes leave the velocity and attitude bounds), hence more states drawn
// from the central fifth of the non-position bounds.
struct Setup {
  std::string world;
  std::vector<double> start;
  std::vector<double> goal;
  int minStates;
  int maxStates;
  double degree;
  double spread;
};

Setup setupFor(const std::string& system) {
  if (system == "double_integrator_2d") {
    return {"wall_gap_2d.json", {2, 2, 0, 0}, {8, 8, 0, 0}, 60, 150, 12.0, 1.0};
  }
  if (system == "linearized_quadrotor") {
    return {"wall_gap_3d.json",
            {2, 3, 3, 0, 0, 0, 0, 0, 0, 0},
            {8, 7, 7, 0, 0, 0, 0, 0, 0, 0},
            150,
            300,
            15.0,
            0.2};
  }
  throw InputError(describeInput("--system", "",
                                 "unknown system \"" + system +
                                     "\"; allowed: double_integrator_2d, "
                                     "linearized_quadrotor"));
}

// Decides whether the steering trajectory of an arc stays collision-free and within bounds.
class EdgeChecker {
 public:
  EdgeChecker(const btit::dynamics::Steering& steering,
              const btit::environments::CollisionChecker& checker, std::vector<double> lower,
              std::vector<double> upper)
      : steering_(steering),
        checker_(checker),
        lower_(std::move(lower)),
        upper_(std::move(upper)) {}

  bool stateValid(const double* x) const {
    for (std::size_t i = 0; i < lower_.size(); ++i) {
      if (!(x[i] >= lower_[i] && x[i] <= upper_[i])) {
        return false;
      }
    }
    return checker_.isValid(x);  // the position: the first dimension() coordinates
  }

  bool edgeValid(const double* x0, const double* x1, const btit::dynamics::SteerResult& r) const {
    const btit::dynamics::Trajectory trajectory = steering_.trajectory(x0, x1, r);
    std::vector<double> x(lower_.size());
    for (int i = 1; i <= kCheckedStatesPerEdge; ++i) {
      trajectory.state(r.tau * i / kCheckedStatesPerEdge, x.data());
      if (!stateValid(x.data())) {
        return false;
      }
    }
    return true;
  }

 private:
  const btit::dynamics::Steering& steering_;
  const btit::environments::CollisionChecker& checker_;
  std::vector<double> lower_, upper_;
};

struct ArcData {
  VertexId from, to;
  double cost;
  btit::dynamics::SteerResult steer;
};

// One random RGG; vertex 0 is the start, 1 the goal, then the samples in drawing order.
struct Instance {
  int dimension = 0;
  std::vector<double> states;  // row-major, dimension values per vertex
  std::vector<ArcData> arcs;
  std::vector<signed char> validity;  // per arc: -1 unknown, 0 invalid, 1 valid
  std::vector<double> heuristic[2];
  const double* state(VertexId v) const { return &states[static_cast<std::size_t>(v) * dimension]; }
};

// The RGG over the first `limit` vertices of an instance (a "batch"), validity cached per
// directed arc in the instance so every search and the oracle share one collision check.
// setLimit grows it in place (the next batch), so one search object can persist across both.
class RggGraph : public SearchGraph {
 public:
  RggGraph(Instance& instance, const EdgeChecker& checker, std::size_t limit)
      : instance_(instance), checker_(checker) {
    setLimit(limit);
  }
  void setLimit(std::size_t limit) {
    out_.assign(limit, {});
    in_.assign(limit, {});
    minimumCost_ = kInfinity;
    for (std::size_t a = 0; a < instance_.arcs.size(); ++a) {
      const ArcData& arc = instance_.arcs[a];
      if (arc.from >= limit || arc.to >= limit) {
        continue;
      }
      out_[arc.from].push_back(a);
      in_[arc.to].push_back(a);
      minimumCost_ = std::min(minimumCost_, arc.cost);
    }
  }
  VertexId root(Direction d) const override { return d == Direction::Forward ? 0 : 1; }
  std::size_t vertexCount() const override { return out_.size(); }
  double heuristic(Direction d, VertexId v) const override {
    return instance_.heuristic[index(d)][v];
  }
  void neighbours(Direction d, VertexId v, std::vector<Arc>& out) override {
    out.clear();
    const bool forward = d == Direction::Forward;
    for (std::size_t a : forward ? out_[v] : in_[v]) {
      const ArcData& arc = instance_.arcs[a];
      out.push_back({forward ? arc.to : arc.from, arc.cost});
    }
  }
  bool isValid(Direction d, VertexId v, VertexId y) override {
    const VertexId from = d == Direction::Forward ? v : y;
    const VertexId to = d == Direction::Forward ? y : v;
    for (std::size_t a : out_[from]) {
      const ArcData& arc = instance_.arcs[a];
      if (arc.to != to) {
        continue;
      }
      signed char& known = instance_.validity[a];
      if (known < 0) {
        known = checker_.edgeValid(instance_.state(from), instance_.state(to), arc.steer) ? 1 : 0;
      }
      return known == 1;
    }
    return false;
  }
  double minimumArcCost() const override {
    return std::isfinite(minimumCost_) ? minimumCost_ : 0.0;
  }

 private:
  Instance& instance_;
  const EdgeChecker& checker_;
  std::vector<std::vector<std::size_t>> out_, in_;
  double minimumCost_ = kInfinity;
};

// The oracle: btit's Dijkstra (common/ShortestPaths.h) over the valid forward arcs.
double dijkstra(SearchGraph& graph) {
  const VertexId start = graph.root(Direction::Forward);
  const VertexId goal = graph.root(Direction::Backward);
  std::vector<Arc> arcs;
  return btit::dijkstra(
             graph.vertexCount(), {start},
             [&](std::size_t v, const auto& visit) {
               graph.neighbours(Direction::Forward, static_cast<VertexId>(v), arcs);
               for (const Arc& a : arcs) visit(a.target, a.cost);
             },
             [&](std::size_t v, std::size_t y) {
               return graph.isValid(Direction::Forward, static_cast<VertexId>(v),
                                    static_cast<VertexId>(y));
             },
             goal)
      .distance[goal];
}

Instance makeInstance(const btit::dynamics::Steering& steering, const EdgeChecker& checker,
                      const std::vector<double>& lower, const std::vector<double>& upper,
                      int positions, const Setup& setup, const Settings& settings,
                      std::mt19937_64& rng) {
  Instance inst;
  const int dim = static_cast<int>(lower.size());
  inst.dimension = dim;
  const int samples =
      std::uniform_int_distribution<int>(settings.minStates, settings.maxStates)(rng);
  inst.states.insert(inst.states.end(), setup.start.begin(), setup.start.end());
  inst.states.insert(inst.states.end(), setup.goal.begin(), setup.goal.end());
  std::vector<double> x(dim);
  for (int s = 0; s < samples;) {
    for (int i = 0; i < dim; ++i) {
      // Positions span the world; the other coordinates the central `spread` share of their
      // bounds (the edge check still uses the full bounds).
      const double s = i < positions ? 1.0 : settings.spread;
      const double mid = 0.5 * (lower[i] + upper[i]);
      const double half = 0.5 * s * (upper[i] - lower[i]);
      x[i] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
    }
    if (!checker.stateValid(x.data())) {
      continue;  // samples lie in X_free
    }
    inst.states.insert(inst.states.end(), x.begin(), x.end());
    ++s;
  }
  const int n = samples + 2;
  // k-nearest neighbours over the full state vector, symmetrised (u, v joined both ways when
  // either is among the other's k nearest): unlike an r-disc, it keeps the degree near k in 10D,
  // where the boundary of the sampling box swallows most of a ball.
  const int k = static_cast<int>(settings.degree);
  std::vector<std::vector<char>> joined(n, std::vector<char>(n, 0));
  std::vector<std::pair<double, int>> byDistance;
  for (int u = 0; u < n; ++u) {
    byDistance.clear();
    for (int v = 0; v < n; ++v) {
      if (v == u) {
        continue;
      }
      double d2 = 0.0;
      for (int i = 0; i < dim; ++i) {
        const double diff = inst.state(u)[i] - inst.state(v)[i];
        d2 += diff * diff;
      }
      byDistance.emplace_back(d2, v);
    }
    const int take = std::min<int>(k, static_cast<int>(byDistance.size()));
    std::partial_sort(byDistance.begin(), byDistance.begin() + take, byDistance.end());
    for (int j = 0; j < take; ++j) {
      joined[u][byDistance[j].second] = 1;
      joined[byDistance[j].second][u] = 1;
    }
  }
  for (int u = 0; u < n; ++u) {
    for (int v = 0; v < n; ++v) {
      if (!joined[u][v]) {
        continue;
      }
      const btit::dynamics::SteerResult r = steering.solve(inst.state(u), inst.state(v));
      if (!(r.cost > 0.0) || !std::isfinite(r.cost)) {
        continue;
      }
      inst.arcs.push_back({static_cast<VertexId>(u), static_cast<VertexId>(v), r.cost, r});
    }
  }
  inst.validity.assign(inst.arcs.size(), -1);
  for (auto& h : inst.heuristic) {
    h.resize(n);
  }
  for (int v = 0; v < n; ++v) {
    inst.heuristic[0][v] = v == 1 ? 0.0 : steering.cost(inst.state(v), inst.state(1));
    inst.heuristic[1][v] = v == 0 ? 0.0 : steering.cost(inst.state(0), inst.state(v));
  }
  return inst;
}

// Median at 0-based index ceil(0.5 (n - 1)) of the sorted values (docs/ARCHITECTURE.md, PDT).
double median(std::vector<double> values) {
  if (values.empty()) {
    return std::nan("");
  }
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(std::ceil(0.5 * (values.size() - 1)))];
}

struct Tally {
  int solved = 0;
  int above = 0;
  std::vector<double> gaps, expansions, checks;
  std::map<std::string, int> reasons;
};

bool sameCost(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// The per-system instance parameters: the command line's, or the system's defaults (Setup).
Settings resolveSettings(Settings settings, const Setup& setup) {
  if (settings.minStates == 0) {
    settings.minStates = setup.minStates;
  }
  if (settings.maxStates == 0) {
    settings.maxStates = setup.maxStates;
  }
  if (settings.degree == 0.0) {
    settings.degree = setup.degree;
  }
  if (settings.spread == 0.0) {
    settings.spread = setup.spread;
  }
  if (settings.maxStates < settings.minStates) {
    throw InputError(describeInput("--max-states", "", "must be >= --min-states"));
  }
  return settings;
}

// The system, its world and the edge checker every instance of it uses; built in place (the
// checker holds references to the steering and the collision checker).
struct SystemUnderTest {
  SystemUnderTest(const std::string& system, const Setup& setup, const Settings& settings)
      : model(btit::dynamics::makeSystem(system)),
        world(btit::environments::loadWorld(settings.worlds + "/" + setup.world)),
        collision(world),
        steering(model),
        lower(samplingBound(model.lower, world.lower)),
        upper(samplingBound(model.upper, world.upper)),
        checker(steering, collision, lower, upper) {}
  SystemUnderTest(const SystemUnderTest&) = delete;
  SystemUnderTest& operator=(const SystemUnderTest&) = delete;

  // The system's state bound with its positions replaced by the world's (sampling bounds).
  static std::vector<double> samplingBound(const Eigen::VectorXd& system,
                                           const Eigen::VectorXd& world) {
    std::vector<double> bound(system.data(), system.data() + system.size());
    for (Eigen::Index i = 0; i < world.size(); ++i) {
      bound[i] = world[i];
    }
    return bound;
  }

  btit::dynamics::LtiSystem model;
  btit::environments::World world;
  btit::environments::CollisionChecker collision;
  btit::dynamics::Steering steering;
  std::vector<double> lower, upper;
  EdgeChecker checker;
};

// The rows of the tables: every registered policy; with --ablation also TC1a plus one of
// MEET's conditions, the spec's "fuzz" view (MEET_SPEC Sec. 3) on these graphs.
class PolicyRows {
 public:
  explicit PolicyRows(bool ablation) : labels_(terminationPolicyNames()) {
    if (!ablation) {
      return;
    }
    const char* labels[] = {"TC1a+TC1b", "TC1a+TC2", "TC1a+TC3",
                            "TC1a+TC4",  "TC1a+TC5", "TC1a+TC6"};
    for (int c = 0; c < 6; ++c) {
      MeetConditions only{c == 0, c == 1, c == 2, c == 3, c == 4, c == 5};
      ablations_[labels[c]] = only;
      labels_.emplace_back(labels[c]);
    }
  }
  // The row labels, registry order first.
  const std::vector<std::string>& labels() const { return labels_; }
  // A fresh policy for the row.
  std::unique_ptr<TerminationPolicy> make(const std::string& label) const {
    auto it = ablations_.find(label);
    if (it == ablations_.end()) {
      return makeTerminationPolicy(label);
    }
    return std::make_unique<MeetTermination>(label, it->second);
  }

 private:
  std::vector<std::string> labels_;
  std::map<std::string, MeetConditions> ablations_;
};

// What one policy did over the solvable instances of one scenario.
void record(Tally& t, double optimum, double cost, double expansions, double checks,
            StopReason why) {
  t.reasons[toString(why)] += 1;
  if (!std::isfinite(cost)) {
    return;
  }
  ++t.solved;
  if (!sameCost(cost, optimum) && cost > optimum) {
    ++t.above;
    t.gaps.push_back(cost / optimum - 1.0);
  }
  t.expansions.push_back(expansions);
  t.checks.push_back(checks);
}

// Runs every policy on one solvable instance in both scenarios: one search (C0 = inf); two
// batches, the first over half of the samples, whose cost is the second search's initial
// incumbent (how the planner calls the search).
void measureInstance(Instance& inst, const EdgeChecker& checker, RggGraph& full, double optimum,
                     const PolicyRows& rows, const Settings& settings,
                     std::map<std::string, Tally>& single, std::map<std::string, Tally>& batched) {
  const std::size_t n = inst.heuristic[0].size();
  for (const std::string& policy : rows.labels()) {
    SearchOptions options;
    options.heuristicUpdate = settings.heuristicUpdate;
    options.treeReuse = settings.treeReuse;
    options.edgeEvaluation = settings.edgeEvaluation;
    options.inflation = settings.inflation;
    options.lazyRecovery = settings.lazyRecovery;
    const SearchResult one = BidirectionalSearch(full, options, rows.make(policy)).run();
    // One search object over a graph that grows from half the samples to all of them.
    RggGraph batch(inst, checker, 2 + (n - 2) / 2);
    BidirectionalSearch batches(batch, options, rows.make(policy));
    const SearchResult first = batches.run();
    batch.setLimit(n);
    batches.setInitialIncumbent(first.cost);
    const SearchResult second = batches.run();
    const double twoBatchCost = std::min(first.cost, second.cost);
    record(single[policy], optimum, one.cost, static_cast<double>(one.totalExpansions()),
           static_cast<double>(one.edgesEvaluated), one.stopReason);
    record(batched[policy], optimum, twoBatchCost,
           static_cast<double>(first.totalExpansions() + second.totalExpansions()),
           static_cast<double>(first.edgesEvaluated + second.edgesEvaluated), second.stopReason);
  }
}

// Prints one scenario's table (Markdown) and returns its rows as JSON.
nlohmann::json tabulate(const PolicyRows& rows, std::map<std::string, Tally>& tallies,
                        int solvable) {
  nlohmann::json table = nlohmann::json::array();
  std::printf(
      "| policy | sound | solved | %% above optimum | median gap | worst gap | median expansions "
      "| median isValid calls | stop reasons |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& policy : rows.labels()) {
    Tally& t = tallies[policy];
    const bool sound = rows.make(policy)->isSound();
    std::string reasons;
    for (const auto& [why, count] : t.reasons) {
      reasons += (reasons.empty() ? "" : ", ") + why + " " + std::to_string(count);
    }
    auto percent = [](double fraction) {
      char text[32];
      std::snprintf(text, sizeof text, "%.2f%%", 100.0 * fraction);
      return std::string(text);
    };
    const std::string medianGap = t.gaps.empty() ? "-" : percent(median(t.gaps));
    const std::string worstGap =
        t.gaps.empty() ? "-" : percent(*std::max_element(t.gaps.begin(), t.gaps.end()));
    const double abovePercent = solvable ? 100.0 * t.above / solvable : 0.0;
    std::printf("| %s | %s | %d/%d | %.1f | %s | %s | %.0f | %.0f | %s |\n", policy.c_str(),
                sound ? "yes" : "no", t.solved, solvable, abovePercent, medianGap.c_str(),
                worstGap.c_str(), median(t.expansions), median(t.checks), reasons.c_str());
    table.push_back({{"policy", policy},
                     {"sound", sound},
                     {"solved", std::to_string(t.solved) + "/" + std::to_string(solvable)},
                     {"above_percent", abovePercent},
                     {"median_gap", medianGap},
                     {"worst_gap", worstGap},
                     {"median_expansions", median(t.expansions)},
                     {"median_isvalid_calls", median(t.checks)},
                     {"stop_reasons", reasons}});
  }
  return table;
}

// Theorem 1 on one system: the instances, every policy on each, and the two tables.
nlohmann::json runSystem(const std::string& system, const Settings& commandLine) {
  const auto started = std::chrono::steady_clock::now();
  const Setup setup = setupFor(system);
  const Settings settings = resolveSettings(commandLine, setup);
  const SystemUnderTest sut(system, setup, settings);
  const PolicyRows rows(settings.ablation);
  std::map<std::string, Tally> single, batched;
  int solvable = 0;
  std::mt19937_64 rng(settings.seed ^ std::hash<std::string>{}(system));
  for (int k = 0; k < settings.instances; ++k) {
    Instance inst = makeInstance(sut.steering, sut.checker, sut.lower, sut.upper,
                                 sut.world.dimension, setup, settings, rng);
    RggGraph full(inst, sut.checker, inst.heuristic[0].size());
    const double optimum = dijkstra(full);
    if (!std::isfinite(optimum)) {
      continue;
    }
    ++solvable;
    measureInstance(inst, sut.checker, full, optimum, rows, settings, single, batched);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf(
      "\n### %s (%s): %d instances of %d-%d states, k = %.0f, spread %.2f; %d solvable "
      "by the oracle; %.1f s\n",
      system.c_str(), setup.world.c_str(), settings.instances, settings.minStates,
      settings.maxStates, settings.degree, settings.spread, solvable, seconds);
  nlohmann::json tables = nlohmann::json::array();
  for (int scenario = 0; scenario < 2; ++scenario) {
    const char* title =
        scenario == 0 ? "One search, C0 = inf:"
                      : "Two batches (first over half the samples; its cost is the second's C0):";
    std::printf("\n%s\n\n", title);
    nlohmann::json table = tabulate(rows, scenario == 0 ? single : batched, solvable);
    tables.push_back({{"title", system + " (" + setup.world + "), " + title}, {"rows", table}});
  }
  std::fflush(stdout);
  return {{"system", system},     {"world", setup.world}, {"instances", settings.instances},
          {"solvable", solvable}, {"seconds", seconds},   {"tables", tables}};
}

// A positive int option (the counts and k of the instances).
int positiveInt(const std::string& text, const std::string& option) {
  return static_cast<int>(
      btit::cli::parseInteger(text, option, 1, std::numeric_limits<int>::max()));
}

// Reads the command line (btit's own parsers, experiments/cli/Parse.h); --help prints the usage
// and returns nullopt.
std::optional<Settings> parseSettings(const btit::cli::Args& args) {
  using btit::cli::parseDouble;
  using btit::cli::requireValue;
  Settings settings;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--instances") {
      settings.instances = positiveInt(requireValue(args, i, arg), arg);
    } else if (arg == "--system") {
      const std::string& system = requireValue(args, i, arg);
      setupFor(system);
      settings.systems = {system};
    } else if (arg == "--seed") {
      settings.seed = static_cast<std::uint64_t>(positiveInt(requireValue(args, i, arg), arg));
    } else if (arg == "--min-states") {
      settings.minStates = positiveInt(requireValue(args, i, arg), arg);
    } else if (arg == "--max-states") {
      settings.maxStates = positiveInt(requireValue(args, i, arg), arg);
    } else if (arg == "--degree") {
      settings.degree = positiveInt(requireValue(args, i, arg), arg);
    } else if (arg == "--spread") {
      const std::string& text = requireValue(args, i, arg);
      settings.spread = parseDouble(text, arg);
      if (!(settings.spread > 0.0 && settings.spread <= 1.0)) {
        throw InputError(
            describeInput(arg, "", "expected a number in (0, 1], got \"" + text + "\""));
      }
    } else if (arg == "--heuristic-update") {
      const std::string& text = requireValue(args, i, arg);
      if (text != "on" && text != "off") {
        throw InputError(describeInput(arg, "", "expected on or off, got \"" + text + "\""));
      }
      settings.heuristicUpdate = text == "on";
    } else if (arg == "--tree-reuse") {
      settings.treeReuse = treeReuseFromString(requireValue(args, i, arg));
    } else if (arg == "--edge-evaluation") {
      settings.edgeEvaluation = edgeEvaluationFromString(requireValue(args, i, arg));
    } else if (arg == "--lazy-recovery") {
      const std::string& text = requireValue(args, i, arg);
      if (text != "repair" && text != "rerun") {
        throw InputError(describeInput(arg, "", "expected repair or rerun, got \"" + text + "\""));
      }
      settings.lazyRecovery = text == "rerun" ? LazyRecovery::Rerun : LazyRecovery::Repair;
    } else if (arg == "--inflation") {
      const double e = parseDouble(requireValue(args, i, arg), arg);
      checkInflation(e, arg);
      settings.inflation = e;
    } else if (arg == "--ablation") {
      settings.ablation = true;
    } else if (arg == "--json") {
      settings.json = requireValue(args, i, arg);
    } else if (arg == "--worlds") {
      settings.worlds = requireValue(args, i, arg);
    } else if (arg == "--help" || arg == "-h") {
      std::cout << "usage: btit_theorem1 [--instances N (1000)] [--system double_integrator_2d|"
                   "linearized_quadrotor (both)] [--seed S (1)] [--min-states N] [--max-states N]"
                   " [--degree K] [--spread S] [--heuristic-update on|off] [--ablation] "
                   "[--worlds DIR] [--tree-reuse restart|persist] [--edge-evaluation eager|lazy]"
                   " [--lazy-recovery repair|rerun] [--inflation E (1)] [--json FILE]\n";
      return std::nullopt;
    } else {
      throw InputError(describeInput(arg, "", "unknown option"));
    }
  }
  return settings;
}

// The command that produced a JSON file, without the output path (no part of what was measured).
std::string measuredCommand(const btit::cli::Args& args) {
  std::string command = "btit_theorem1";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") {
      ++i;
      continue;
    }
    command += " " + args[i];
  }
  return command;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const btit::cli::Args args(argv + 1, argv + argc);
    const std::optional<Settings> parsed = parseSettings(args);
    if (!parsed) {
      return 0;
    }
    const Settings& settings = *parsed;
    std::printf(
        "btit_theorem1: %d instances per system, seed %llu, %d checked states per edge, "
        "heuristic update %s\n",
        settings.instances, static_cast<unsigned long long>(settings.seed), kCheckedStatesPerEdge,
        settings.heuristicUpdate ? "on" : "off");
    if (settings.treeReuse != TreeReuse::Restart ||
        settings.edgeEvaluation != EdgeEvaluation::Eager || settings.inflation != 1.0) {
      std::printf("tree reuse %s, edge evaluation %s (%s), inflation %g\n",
                  toString(settings.treeReuse), toString(settings.edgeEvaluation),
                  toString(settings.lazyRecovery), settings.inflation);
    }
    // The output file is opened before the (long) run, so that a bad path fails at once.
    std::ofstream json;
    if (!settings.json.empty()) {
      json.open(settings.json);
      if (!json) {
        throw InputError(describeInput("--json", "", "cannot write '" + settings.json + "'"));
      }
    }
    nlohmann::json tables = nlohmann::json::array();
    nlohmann::json systems = nlohmann::json::array();
    for (const std::string& system : settings.systems) {
      nlohmann::json result = runSystem(system, settings);
      for (const auto& table : result["tables"]) tables.push_back(table);
      result.erase("tables");
      systems.push_back(result);
    }
    if (json.is_open()) {
      const std::string command = measuredCommand(args);
      json << nlohmann::json{{"command", command}, {"systems", systems}, {"tables", tables}}.dump(1)
           << "\n";
      if (!json) {
        throw InputError(describeInput("--json", "", "could not write '" + settings.json + "'"));
      }
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "btit_theorem1: " << e.what() << "\n";
    return 2;
  }
}
