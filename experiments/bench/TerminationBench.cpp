#include "experiments/bench/TerminationBench.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <queue>
#include <random>

#include "algorithms/btitstar/SearchGraph.h"
#include "common/Error.h"

namespace btit::btitstar {

/// Writes a SearchState for the benchmarks (SearchState befriends it): the tables a search
/// would have filled, and the incumbent.
class SearchStateEditor {
 public:
  /// g, parent and closed tables of both directions, and the incumbent cost.
  static void assign(SearchState& state, const std::array<std::vector<double>, 2>& g,
                     const std::array<std::vector<VertexId>, 2>& parent,
                     const std::array<std::vector<char>, 2>& closed, double incumbent) {
    for (Direction d : kDirections) {
      const std::size_t i = index(d);
      for (std::size_t v = 0; v < state.vertexCount(); ++v) {
        SearchState::Record& r = state.record(d, static_cast<VertexId>(v));
        r.g = g[i][v];
        r.parent = parent[i][v];
        r.closed = closed[i][v] != 0;
      }
    }
    state.incumbentCost_ = incumbent;
  }
  /// The search's own writes when it expands x on d (Alg. 2 l. 1).
  static void close(SearchState& state, Direction d, VertexId x) {
    state.record(d, x).closed = true;
  }
  /// The search's own work when an arc improves g_d(y) (Alg. 2 l. 11-13): the writes of g and
  /// the parent, and the reads every search makes there whatever its policy: y's key for the
  /// pruning test and the queue (h_d(y)), and g on the other side for the meeting test
  /// (BidirectionalSearch::expand). Returns their sum, so the reads are not optimised away.
  /// The search's own reads when it finds the tops (BidirectionalSearch::chooseSide): the
  /// lazy-deletion test of each queue's top entry (liveTop, SearchState::isLive) reads the
  /// top's closed flag and g on its side, every iteration whatever the policy, so the record
  /// of the side not expanded is in the cache when beforeExpansion reads it. Returns the sum of
  /// what it read.
  static double readTops(const SearchState& state, const SideChoice& choice) {
    double read = 0.0;
    for (Direction d : kDirections) {
      const VertexId top = choice.top[index(d)];
      if (top != kNoVertex && !state.isClosed(d, top)) read += state.costToCome(d, top);
    }
    return read;
  }
  static double improve(SearchState& state, Direction d, VertexId x, VertexId y, double g) {
    state.record(d, y).g = g;
    state.record(d, y).parent = x;
    return state.keyFor(d, y, g) + state.costToCome(opposite(d), y);
  }
};

}  // namespace btit::btitstar

namespace btit::bench {

using btitstar::Direction;
using btitstar::index;
using btitstar::kInfinity;
using btitstar::kNoVertex;
using btitstar::SearchState;
using btitstar::SearchStateEditor;
using btitstar::StopReason;
using btitstar::VertexId;
using nlohmann::json;

namespace {

std::vector<std::pair<double, double>> readPairs(const json& value, const std::string& path,
                                                 const std::string& field) {
  if (!value.is_array() || value.empty()) {
    throw InputError(path + ": " + field + ": expected a non-empty array of [a, b] pairs");
  }
  std::vector<std::pair<double, double>> pairs;
  for (const json& item : value) {
    if (!item.is_array() || item.size() != 2 || !item[0].is_number() || !item[1].is_number()) {
      throw InputError(path + ": " + field + ": expected [a, b] number pairs, got " + item.dump());
    }
    pairs.emplace_back(item[0].get<double>(), item[1].get<double>());
  }
  return pairs;
}

/// MM's rule by scanning the open lists: the bookkeeping is an unordered open list per
/// direction (append when queued, swap-remove when expanded), the check three minima over it.
class MmNaiveTermination : public btitstar::TerminationPolicy {
 public:
  std::string name() const override { return "mm-naive"; }
  bool isSound() const override { return true; }  // MM's rule, as mm
  bool permitsPruning() const override { return false; }
  void begin(const SearchState& state) override {
    epsilon_ = state.minimumArcCost();
    for (std::size_t i = 0; i < 2; ++i) {
      open_[i].clear();
      position_[i].assign(state.vertexCount(), kAbsent);
    }
  }
  void onQueued(const SearchState& state, Direction d, VertexId v) override {
    const std::size_t i = index(d);
    const Entry entry{state.costToCome(d, v), state.heuristic(d, v), v};
    if (position_[i][v] == kAbsent) {
      position_[i][v] = static_cast<std::uint32_t>(open_[i].size());
      open_[i].push_back(entry);
    } else {
      open_[i][position_[i][v]] = entry;  // re-keyed: its g improved
    }
  }
  void onExpansionStart(const SearchState&, Direction d, VertexId x) override {
    const std::size_t i = index(d);
    const std::uint32_t at = position_[i][x];
    if (at == kAbsent) return;
    open_[i][at] = open_[i].back();
    position_[i][open_[i][at].vertex] = at;
    open_[i].pop_back();
    position_[i][x] = kAbsent;
  }
  std::optional<StopReason> beforeExpansion(const SearchState& state,
                                            const btitstar::SideChoice&) override {
    const double U = state.incumbentCost();
    if (!(U < kInfinity)) return std::nullopt;
    std::array<double, 2> pr{kInfinity, kInfinity}, f{kInfinity, kInfinity},
        g{kInfinity, kInfinity};
    for (std::size_t i = 0; i < 2; ++i) {
      for (const Entry& e : open_[i]) {
        const double fe = e.g + e.h;
        pr[i] = std::min(pr[i], std::max(fe, 2.0 * e.g));
        f[i] = std::min(f[i], fe);
        g[i] = std::min(g[i], e.g);
      }
    }
    const double bound = std::max({std::min(pr[0], pr[1]), f[0], f[1], g[0] + g[1] + epsilon_});
    if (U <= bound) return StopReason::MmBound;
    return std::nullopt;
  }

 private:
  struct Entry {
    double g;
    double h;
    VertexId vertex;
  };
  static constexpr std::uint32_t kAbsent = 0xffffffffu;
  double epsilon_ = 0.0;
  std::array<std::vector<Entry>, 2> open_;
  std::array<std::vector<std::uint32_t>, 2> position_;
};

}  // namespace

/// The vertex table of the workload as a SearchGraph, read once by SearchState's constructor.
class TerminationWorkload::Table : public btitstar::SearchGraph {
 public:
  std::array<std::vector<double>, 2> h;
  VertexId root(Direction d) const override { return d == Direction::Forward ? 0 : 1; }
  std::size_t vertexCount() const override { return h[0].size(); }
  double heuristic(Direction d, VertexId v) const override { return h[index(d)][v]; }
  void neighbours(Direction, VertexId, std::vector<btitstar::Arc>& out) override { out.clear(); }
  bool isValid(Direction, VertexId, VertexId) override { return true; }
};

RecordedSearch loadRecordedSearch(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open the recorded search");
  json record;
  try {
    record = json::parse(file);
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed JSON: " + e.what());
  }
  RecordedSearch data;
  if (!record.contains("incumbent") || !record["incumbent"].is_number()) {
    throw InputError(path + ": incumbent: expected a number");
  }
  data.problem = record.value("problem", std::string());
  data.incumbent = record["incumbent"].get<double>();
  for (const char* side : {"forward", "backward"}) {
    const std::size_t i = std::string(side) == "forward" ? 0 : 1;
    data.open[i] = readPairs(record["open"][side], path, std::string("open.") + side);
    data.arcs[i] = readPairs(record["arcs"][side], path, std::string("arcs.") + side);
  }
  if (!record["queued_per_expansion"].is_array() || record["queued_per_expansion"].empty()) {
    throw InputError(path + ": queued_per_expansion: expected a non-empty array");
  }
  data.queuedPerExpansion = record["queued_per_expansion"].get<std::vector<int>>();
  return data;
}

std::unique_ptr<btitstar::TerminationPolicy> makeBenchPolicy(const std::string& name) {
  if (name == "mm-naive") return std::make_unique<MmNaiveTermination>();
  return btitstar::makeTerminationPolicy(name);
}

// Builds a workload in three steps (tables, the initial open lists, the recorded expansions),
// drawing from one random stream in that order, so that a seed gives one workload.
class TerminationWorkload::Builder {
 public:
  Builder(TerminationWorkload& workload, const RecordedSearch& data, std::size_t openSize,
          std::uint64_t seed)
      : w_(workload),
        data_(data),
        openSize_(openSize),
        random_(seed),
        stepCount_(std::max<std::size_t>(8192, openSize / 8)),
        vertices_(2 + openSize + stepCount_) {}

  // Vertex ids in random order (0 and 1 are the roots, then the open vertices, then one new
  // vertex per step), empty trees, and every vertex's h on each side from that side's
  // recorded open lists (overwritten where a recorded pair or arc gives it).
  void initialiseTables() {
    ids_.resize(vertices_ - 2);
    std::iota(ids_.begin(), ids_.end(), VertexId{2});
    std::shuffle(ids_.begin(), ids_.end(), random_);
    auto& h = w_.graph_->h;
    for (std::size_t i = 0; i < 2; ++i) {
      g_[i].assign(vertices_, kInfinity);
      parent_[i].assign(vertices_, kNoVertex);
      closed_[i].assign(vertices_, 0);
      h[i].assign(vertices_, 0.0);
      openPosition_[i].assign(vertices_, SIZE_MAX);
    }
    for (std::size_t v = 2; v < vertices_; ++v) {
      for (std::size_t i = 0; i < 2; ++i) {
        h[i][v] = data_.open[i][pick(data_.open[i].size())].second;
      }
    }
    const double rootH = data_.incumbent / 2.0;
    h[0][0] = rootH;  // start: h_F = an estimate of c*(start, goal), h_B = 0
    h[1][1] = rootH;
    h[1][0] = h[0][1] = 0.0;
    g_[0][0] = g_[1][1] = 0.0;
    closed_[0][0] = closed_[1][1] = 1;
  }

  // openCount_ open vertices per side, children of that side's root, g and h drawn from the
  // recorded open lists.
  void openInitialLists() {
    std::size_t next = 0;
    for (std::size_t i = 0; i < 2; ++i) {
      for (std::size_t n = 0; n < w_.openCount_[i]; ++n) {
        const VertexId v = ids_[next++];
        const auto [gv, hv] = data_.open[i][pick(data_.open[i].size())];
        g_[i][v] = gv * jitter_(random_);
        w_.graph_->h[i][v] = hv;
        parent_[i][v] = static_cast<VertexId>(i);  // the root of that side
        queue(i, v);
        w_.initialOpen_[i].push_back(v);
      }
    }
  }

  // The expansions: each step picks the side as the search does, closes its top and queues
  // successors as the recorded search did.
  void expandSteps() {
    for (std::size_t t = 0; t < stepCount_; ++t) w_.steps_.push_back(step(t));
  }

  // C above every key: the search goes on and every condition is evaluated (a running search
  // has queued nothing with k >= C anyway: pruning).
  double incumbent() const { return 1.001 * std::max(maxKey_, meetingCost_); }

 private:
  struct Entry {
    double key;
    double g;
    VertexId v;
    bool operator>(const Entry& o) const { return key != o.key ? key > o.key : g > o.g; }
  };
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

  std::size_t pick(std::size_t size) {
    return std::uniform_int_distribution<std::size_t>(0, size - 1)(random_);
  }

  void queue(std::size_t i, VertexId v) {
    const double gv = g_[i][v];
    const double k = gv + std::max(w_.graph_->h[i][v], gv);  // heuristic update on: max(f, 2g)
    maxKey_ = std::max(maxKey_, k);
    queues_[i].push({k, gv, v});
    if (openPosition_[i][v] == SIZE_MAX) {
      openPosition_[i][v] = openIds_[i].size();
      openIds_[i].push_back(v);
    }
  }

  void unopen(std::size_t i, VertexId v) {
    const std::size_t at = openPosition_[i][v];
    openIds_[i][at] = openIds_[i].back();
    openPosition_[i][openIds_[i][at]] = at;
    openIds_[i].pop_back();
    openPosition_[i][v] = SIZE_MAX;
  }

  // Both queues' live tops and the side the search would expand (MEET_SPEC Sec. 1).
  btitstar::SideChoice chooseSide() {
    btitstar::SideChoice choice;
    for (std::size_t i = 0; i < 2; ++i) {
      Queue& q = queues_[i];
      while (!q.empty() && (closed_[i][q.top().v] || q.top().g != g_[i][q.top().v])) q.pop();
      if (!q.empty()) {
        choice.top[i] = q.top().v;
        choice.topKey[i] = q.top().key;
      }
    }
    const auto topG = [&](std::size_t i) {
      return choice.top[i] == kNoVertex ? kInfinity : g_[i][choice.top[i]];
    };
    const bool forward = choice.top[1] == kNoVertex ||
                         (choice.top[0] != kNoVertex &&
                          (choice.topKey[0] < choice.topKey[1] ||
                           (choice.topKey[0] == choice.topKey[1] && topG(0) <= topG(1))));
    choice.side = forward ? Direction::Forward : Direction::Backward;
    return choice;
  }

  // The meeting of the first step: its new vertex is already in the other tree (o). The state
  // before this step is the one every replay starts from.
  void placeMeeting(std::size_t o) {
    const VertexId meetingVertex = ids_[openSize_];
    g_[o][meetingVertex] = data_.open[o][pick(data_.open[o].size())].first;
    parent_[o][meetingVertex] = static_cast<VertexId>(o);
    closed_[o][meetingVertex] = 1;
    w_.initialG_ = g_;
    w_.initialParent_ = parent_;
    w_.initialClosed_ = closed_;
  }

  Step step(std::size_t t) {
    Step step;
    step.choice = chooseSide();
    const std::size_t i = index(step.choice.side);
    const VertexId x = step.choice.top[i];
    step.x = x;
    if (t == 0) placeMeeting(1 - i);
    closed_[i][x] = 1;
    queues_[i].pop();
    unopen(i, x);
    step.begin = static_cast<std::uint32_t>(w_.successors_.size());
    // One new vertex keeps the open list at its size; the recorded count says how many more
    // successors this expansion queued, each an open vertex whose g improves.
    const int queued = std::max(1, data_.queuedPerExpansion[pick(data_.queuedPerExpansion.size())]);
    for (int s = 0; s < queued; ++s) {
      const auto [dg, dh] = data_.arcs[i][pick(data_.arcs[i].size())];
      const double gy = (g_[i][x] + std::max(dg, 1e-9)) * jitter_(random_);
      VertexId y = kNoVertex;
      if (s == 0) {
        y = ids_[openSize_ + t];
        w_.graph_->h[i][y] = std::max(0.0, w_.graph_->h[i][x] + dh);
        if (t == 0) meetingCost_ = gy + g_[1 - i][y];
      } else {
        const VertexId z = openIds_[i][pick(openIds_[i].size())];
        if (!(gy < g_[i][z])) continue;  // this arc does not improve z
        y = z;
      }
      g_[i][y] = gy;
      parent_[i][y] = x;
      queue(i, y);
      w_.successors_.push_back({y, gy, s == 0 && t == 0, meetingCost_});
    }
    step.end = static_cast<std::uint32_t>(w_.successors_.size());
    return step;
  }

  TerminationWorkload& w_;
  const RecordedSearch& data_;
  const std::size_t openSize_;
  std::mt19937_64 random_;
  // Ties are broken by the search's order rules; a tiny jitter keeps resampled values distinct
  // so that "g changed" (the lazy-deletion test of the queues and of mm's heaps) stays exact.
  std::uniform_real_distribution<double> jitter_{1.0, 1.0 + 1e-9};
  const std::size_t stepCount_;
  const std::size_t vertices_;
  std::vector<VertexId> ids_;
  std::array<std::vector<double>, 2> g_;
  std::array<std::vector<VertexId>, 2> parent_;
  std::array<std::vector<char>, 2> closed_;
  std::array<Queue, 2> queues_;
  std::array<std::vector<VertexId>, 2> openIds_;
  std::array<std::vector<std::size_t>, 2> openPosition_;
  double maxKey_ = 0.0;
  double meetingCost_ = 0.0;
};

TerminationWorkload::TerminationWorkload(const RecordedSearch& data, std::size_t openSize,
                                         std::uint64_t seed)
    : graph_(std::make_unique<Table>()) {
  if (openSize < 2) {
    throw InputError(
        "termination workload: open size must be >= 2 (one open vertex per side), "
        "got " +
        std::to_string(openSize));
  }
  const double shareForward = static_cast<double>(data.open[0].size()) /
                              static_cast<double>(data.open[0].size() + data.open[1].size());
  openCount_[0] = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::llround(shareForward * static_cast<double>(openSize))), 1,
      openSize - 1);
  openCount_[1] = openSize - openCount_[0];
  Builder builder(*this, data, openSize, seed);
  builder.initialiseTables();
  builder.openInitialLists();
  builder.expandSteps();
  incumbent_ = builder.incumbent();
  state_ = std::make_unique<SearchState>(*graph_, /*heuristicUpdate=*/true, incumbent_);
}

TerminationWorkload::~TerminationWorkload() = default;

void TerminationWorkload::reset(btitstar::TerminationPolicy& policy) {
  SearchStateEditor::assign(*state_, initialG_, initialParent_, initialClosed_, incumbent_);
  policy.begin(*state_);
  for (Direction d : btitstar::kDirections) {
    for (VertexId v : initialOpen_[index(d)]) policy.onQueued(*state_, d, v);
  }
}

int TerminationWorkload::step(btitstar::TerminationPolicy& policy, std::size_t t) {
  const Step& s = steps_[t];
  const Direction d = s.choice.side;
  SearchState& state = *state_;
  int stops = 0;
  // The vertices of this step through the previous step's reads (chain_ is always 0, but
  // computed from them): in a search the next tops come out of queues keyed by what the last
  // expansion read, so a step's loads cannot start before the last step's have arrived.
  // Without it the trace's ids let the processor run ahead into the next steps' cache misses,
  // which a search cannot do, and a policy whose hooks add instructions to the loop shortens
  // that run-ahead and pays for misses that are the search's.
  const VertexId z = chain_;
  btitstar::SideChoice choice = s.choice;
  for (VertexId& top : choice.top) {
    if (top != kNoVertex) top ^= z;
  }
  const VertexId x = s.x ^ z;
  double searchReads = SearchStateEditor::readTops(state, choice);
  if (policy.beforeExpansion(state, choice)) ++stops;
  SearchStateEditor::close(state, d, x);
  policy.onExpansionStart(state, d, x);
  for (std::uint32_t k = s.begin; k < s.end; ++k) {
    const Successor& y = successors_[k];
    const VertexId v = y.vertex ^ z;
    searchReads += SearchStateEditor::improve(state, d, x, v, y.g);
    policy.onQueued(state, d, v);
    policy.onSuccessor(state, d, x, v, true);
    if (y.meeting) policy.onMeeting(state, d, x, v, y.meetingCost, true);
  }
  if (policy.afterExpansion(state, d, x)) ++stops;
  searchReads_ += searchReads;
  chain_ = static_cast<VertexId>(searchReads < 0.0);  // keys and g are never negative
  return stops;
}

double TerminationWorkload::successorsPerStep() const {
  return static_cast<double>(successors_.size()) / static_cast<double>(steps_.size());
}

}  // namespace btit::bench
