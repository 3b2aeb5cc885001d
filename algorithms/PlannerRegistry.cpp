#include "algorithms/PlannerRegistry.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <memory>
#include <utility>

#include "algorithms/ParameterCheck.h"
#include "algorithms/planners/BTITstar.h"
#include "algorithms/planners/EITstar.h"
#include "common/Error.h"
#include "common/Registry.h"
#include "common/Text.h"

namespace btit::algorithms {

namespace {

// OMPL 1.5.2 warns from constructors and from deprecated getters (BIT*'s "this option no longer
// has any effect"), and setParam logs what makePlanner reports as an InputError anyway.
class QuietOmpl {
 public:
  QuietOmpl() : previous_(ompl::msg::getLogLevel()) { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
  ~QuietOmpl() { ompl::msg::setLogLevel(previous_); }
  QuietOmpl(const QuietOmpl&) = delete;
  QuietOmpl& operator=(const QuietOmpl&) = delete;

 private:
  ompl::msg::LogLevel previous_;
};

template <typename Planner, typename... Extra>
std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&)> factory(
    Extra... extra) {
  return [extra...](const ompl::base::SpaceInformationPtr& si) -> ompl::base::PlannerPtr {
    return std::make_shared<Planner>(si, extra...);
  };
}

// The registry, built-in planners first.
Registry<PlannerEntry>& registry() {
  using kinodynamic::HeuristicMode;
  // The paper's experiments use r-disc neighbourhoods for every planner, and 200 samples per
  // batch for the batch planners (its DI setting; experiments/defaults.json holds the same, a
  // test keeps the two equal), so `btit plan` and `btit run` plan alike.
  const std::map<std::string, std::string> kRdisc = {{"use_k_nearest", "0"}};
  const std::map<std::string, std::string> kRdiscBatch = {{"use_k_nearest", "0"},
                                                          {"samples_per_batch", "200"}};
  // AIT* alone tracks approximate solutions by default; btit reports exact ones only.
  const std::map<std::string, std::string> kRdiscBatchExactOnly = {
      {"use_k_nearest", "0"}, {"samples_per_batch", "200"}, {"find_approximate_solutions", "0"}};
  // EIT* calls its batch size batch_size.
  const std::map<std::string, std::string> kEitstar = {
      {"use_k_nearest", "0"}, {"batch_size", "200"}, {"find_approximate_solutions", "0"}};
  // RRT* and Informed RRT* reuse a neighbour's failed check of the edge neighbour -> new for
  // the rewiring edge new -> neighbour (it only skips a rewiring); without delayed collision
  // checking they would also reuse a successful one, and accept unchecked directed edges.
  const std::map<std::string, std::string> kDirectedRewiring = {{"delay_collision_checking", "1"}};
  // RRTConnect's goal tree would chain intermediate states in the wrong direction.
  const std::map<std::string, std::string> kNoIntermediateStates = {{"intermediate_states", "0"}};
  // Adding a built-in planner is one entry here (docs/EXTENDING.md; algorithms/README.md says
  // what each does with the directed steering cost); a program adds its own with
  // registerPlanner.
  static Registry<PlannerEntry> entries(
      "planner", "--planner",
      {
          // BIT* and ABIT* default to k-nearest in 1.5.2 and rename themselves when toggled; built
          // under their k-nearest names, they take their plain names once r-disc is set.
          {"bitstar", "OMPL's Batch Informed Trees (BIT*)", HeuristicMode::Steering,
           factory<ompl::geometric::BITstar>(std::string("kBITstar")), kRdiscBatch},
          {"abitstar", "OMPL's Advanced BIT* (ABIT*)", HeuristicMode::Steering,
           factory<ompl::geometric::ABITstar>(std::string("kABITstar")), kRdiscBatch},
          // AIT* needs a symmetric heuristic (algorithms/README.md, "The AIT* heuristic"): the
          // tighter min(c*(a, b), c*(b, a)) solved lab_dir in 77% of 30 trials against 50% with
          // the position bound, which stays registered for comparison.
          {"aitstar", "OMPL's Adaptively Informed Trees (AIT*)", HeuristicMode::SymmetricSteering,
           factory<ompl::geometric::AITstar>(), kRdiscBatchExactOnly},
          {"aitstar-position-bound", "OMPL's AIT* with the symmetric position bound (looser)",
           HeuristicMode::SymmetricPositionBound, factory<ompl::geometric::AITstar>(),
           kRdiscBatchExactOnly},
          {"btitstar",
           "btit's Bidirectional Tight Informed Trees (BTIT*)",
           HeuristicMode::Steering,
           factory<planners::BTITstar>(),
           {}},
          {"eitstar", "btit's Effort Informed Trees (EIT*)", HeuristicMode::Steering,
           factory<planners::EITstar>(), kEitstar},
          {"rrtstar", "OMPL's RRT* (r-disc)", HeuristicMode::Steering,
           factory<ompl::geometric::RRTstar>(), kRdisc, kDirectedRewiring},
          {"informedrrtstar", "OMPL's Informed RRT* (r-disc, btit's informed sampler)",
           HeuristicMode::Steering, factory<ompl::geometric::InformedRRTstar>(), kRdisc,
           kDirectedRewiring},
          {"rrtconnect",
           "OMPL's RRT-Connect (feasibility only, not optimising)",
           HeuristicMode::Steering,
           factory<ompl::geometric::RRTConnect>(false),
           {},
           kNoIntermediateStates},
      });
  return entries;
}

}  // namespace

const std::vector<PlannerEntry>& plannerEntries() {
  return registry().entries();
}

void registerPlanner(PlannerEntry entry) {
  registry().checkName(entry);
  if (!entry.create) {
    throw InputError(describeInput("--planner", "",
                                   "cannot register planner '" + entry.name + "': no create()"));
  }
  registry().add(std::move(entry));
}

const PlannerEntry& findPlanner(const std::string& name) {
  return registry().find(name);
}

std::vector<std::string> plannerNames() {
  return registry().names();
}

ompl::base::PlannerPtr makePlanner(const std::string& name,
                                   const ompl::base::SpaceInformationPtr& si,
                                   const std::map<std::string, std::string>& params) {
  const QuietOmpl quiet;
  const auto& entry = findPlanner(name);
  auto planner = entry.create(si);
  auto& declared = planner->params();
  for (const auto& [key, value] : entry.defaults) {
    declared.setParam(key, value);
  }
  // Required values are read back in OMPL's own spelling ("1" may read back as "true").
  std::map<std::string, std::string> required;
  for (const auto& [key, value] : entry.required) {
    declared.setParam(key, value);
    required[key] = declared.getParam(key)->getValue();
  }
  for (const auto& [key, text] : params) {
    std::string option = "--set ";
    option += key;
    option += "=";
    option += text;
    if (!declared.hasParam(key)) {
      std::vector<std::string> allowed;
      declared.getParamNames(allowed);
      throw InputError(describeInput(option, "",
                                     "planner '" + name + "' has no parameter '" + key +
                                         "' (allowed: " + joined(allowed) + ")"));
    }
    // btit checks the value against the declaration before OMPL parses it (ParameterCheck.h).
    const CheckedValue checked = checkParameterValue(declarationOf(*declared.getParam(key)), text);
    if (!checked.problem.empty()) {
      throw InputError(describeInput(
          option, "", "planner '" + name + "' parameter '" + key + "' " + checked.problem));
    }
    const std::string& value = checked.canonical;
    if (const auto fixed = required.find(key); fixed != required.end()) {
      if (declared.setParam(key, value) && declared.getParam(key)->getValue() == fixed->second) {
        continue;
      }
      throw InputError(
          describeInput(option, "",
                        "planner '" + name + "' needs " + key + "=" + entry.required.at(key) +
                            " to stay correct with directed edges (see algorithms/README.md)"));
    }
    if (!declared.setParam(key, value)) {
      throw InputError(describeInput(
          option, "",
          "planner '" + name + "' refused value '" + text + "' for parameter '" + key + "'"));
    }
  }
  return planner;
}

std::vector<DeclaredParameter> declaredParameters(const std::string& name) {
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(2);
  space->setBounds(0.0, 1.0);
  const auto instance =
      makePlanner(name, std::make_shared<ompl::base::SpaceInformation>(space), {});
  const auto values = plannerParameters(*instance);
  std::vector<DeclaredParameter> declared;
  for (const auto& [key, param] : instance->params().getParams()) {
    declared.push_back({key, values.at(key), param->getRangeSuggestion()});
  }
  return declared;
}

std::map<std::string, std::string> plannerParameters(const ompl::base::Planner& planner) {
  const QuietOmpl quiet;
  std::map<std::string, std::string> values;
  planner.params().getParams(values);
  return values;
}

}  // namespace btit::algorithms
