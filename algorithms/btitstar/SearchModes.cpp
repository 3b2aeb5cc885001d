#include "algorithms/btitstar/SearchModes.h"

#include <cmath>
#include <sstream>

#include "common/Error.h"
#include "common/Text.h"

namespace btit::btitstar {

const char* toString(TreeReuse reuse) {
  return reuse == TreeReuse::Persist ? "persist" : "restart";
}

const char* toString(EdgeEvaluation evaluation) {
  return evaluation == EdgeEvaluation::Lazy ? "lazy" : "eager";
}

const char* toString(LazyRecovery recovery) {
  return recovery == LazyRecovery::Rerun ? "rerun" : "repair";
}

std::vector<std::string> treeReuseNames() {
  return {"restart", "persist"};
}

std::vector<std::string> edgeEvaluationNames() {
  return {"eager", "lazy"};
}

TreeReuse treeReuseFromString(const std::string& name) {
  if (name == "restart") {
    return TreeReuse::Restart;
  }
  if (name == "persist") {
    return TreeReuse::Persist;
  }
  throw InputError(describeInput(
      "tree_reuse", "", "unknown value \"" + name + "\"; allowed: " + joined(treeReuseNames())));
}

EdgeEvaluation edgeEvaluationFromString(const std::string& name) {
  if (name == "eager") {
    return EdgeEvaluation::Eager;
  }
  if (name == "lazy") {
    return EdgeEvaluation::Lazy;
  }
  throw InputError(
      describeInput("edge_evaluation", "",
                    "unknown value \"" + name + "\"; allowed: " + joined(edgeEvaluationNames())));
}

void checkInflation(double e, const std::string& field) {
  if (!std::isfinite(e) || !(e >= 1.0)) {
    std::ostringstream value;
    value << e;
    throw InputError(describeInput(field, "", "must be a finite number >= 1, got " + value.str()));
  }
}

}  // namespace btit::btitstar
