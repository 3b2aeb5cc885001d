// The problem descriptor loader: defaults, and an InputError naming file, field and value for
// every kind of bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "algorithms/Problem.h"
#include "algorithms/SystemJson.h"
#include "common/Error.h"
#include "dynamics/Steering.h"
#include "tests/algorithms/TestSupport.h"

namespace btit::algorithms {
namespace {

using testing::dataPath;

nlohmann::json goodDescriptor() {
  std::ifstream in(dataPath("good.problem.json"));
  return nlohmann::json::parse(in);
}

// Parses a modified good descriptor and returns the error message ("" when it parsed).
std::string errorOf(const nlohmann::json& descriptor) {
  try {
    parseProblem(descriptor, "case.json", dataPath(""));
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ProblemLoader, GoodFileResolvesBoundsFromWorldAndSystem) {
  const Problem problem = loadProblem(dataPath("good.problem.json"));
  EXPECT_EQ(problem.system.name, "double_integrator_2d");
  EXPECT_EQ(problem.world.name, "small_world_2d");
  EXPECT_DOUBLE_EQ(problem.system.upper(0), 10.0);  // position from the world
  EXPECT_DOUBLE_EQ(problem.system.upper(1), 10.0);
  EXPECT_DOUBLE_EQ(problem.system.upper(2), 2.0);  // velocity from the system
  EXPECT_DOUBLE_EQ(problem.system.lower(3), -2.0);
  EXPECT_EQ(problem.start, Eigen::Vector4d(1, 1, 0, 0));
  EXPECT_EQ(problem.goal, Eigen::Vector4d(9, 9, 0, 0));
}

TEST(ProblemLoader, InlineWorldAndExplicitStateBounds) {
  const Problem problem = loadProblem(dataPath("inline.problem.json"));
  EXPECT_EQ(problem.world.name, "inline");
  EXPECT_DOUBLE_EQ(problem.system.upper(0), 6.0);
  EXPECT_DOUBLE_EQ(problem.system.upper(2), 1.0);
  EXPECT_DOUBLE_EQ(problem.world.robotRadius, 0.1);
}

TEST(ProblemLoader, RepositoryProblemsLoad) {
  for (const char* name :
       {"lab_dir", "lab_lq", "wall_gap_di", "wall_gap_lq", "empty_di", "empty_lq"}) {
    EXPECT_NO_THROW(
        loadProblem(testing::sourcePath("environments/worlds/") + name + ".problem.json"))
        << name;
  }
}

TEST(ProblemLoader, MalformedJsonNamesTheFile) {
  try {
    loadProblem(dataPath("malformed.problem.json"));
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("malformed.problem.json"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("malformed JSON"), std::string::npos);
  }
}

TEST(ProblemLoader, MissingProblemFileIsAnInputError) {
  EXPECT_THROW(loadProblem(dataPath("absent.problem.json")), InputError);
}

TEST(ProblemLoader, MissingWorldFileNamesTheField) {
  try {
    loadProblem(dataPath("missing_world.problem.json"));
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("missing_world.problem.json: world"), std::string::npos) << message;
    EXPECT_NE(message.find("no_such_world.json"), std::string::npos) << message;
  }
}

// The good descriptor with a damped double integrator written inline, and state bounds.
void inlineDrag(nlohmann::json& j) {
  j["system"] = nlohmann::json::parse(R"({
    "name": "drag",
    "A": [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, -0.5, 0], [0, 0, 0, -0.5]],
    "B": [[0, 0], [0, 0], [1, 0], [0, 1]],
    "R": [[1, 0], [0, 1]],
    "state_names": ["px", "py", "vx", "vy"],
    "position_dimension": 2})");
  j["state_bounds"] = {{"lower", {0, 0, -2, -2}}, {"upper", {10, 10, 2, 2}}};
}

TEST(ProblemLoader, InlineSystemObjectWithDefaults) {
  nlohmann::json descriptor = goodDescriptor();
  inlineDrag(descriptor);
  descriptor["system"].erase("state_names");
  const Problem problem = parseProblem(descriptor, "case.json", dataPath(""));
  EXPECT_EQ(problem.system.name, "drag");
  EXPECT_EQ(problem.system.A(2, 2), -0.5);
  EXPECT_EQ(problem.system.c, Eigen::VectorXd::Zero(4));  // c defaults to zero
  EXPECT_EQ(problem.system.stateNames, (std::vector<std::string>{"x1", "x2", "x3", "x4"}));
  EXPECT_DOUBLE_EQ(problem.system.upper(2), 2.0);
  EXPECT_FALSE(dynamics::Steering(problem.system).graded());
}

TEST(ProblemLoader, SystemFileIsResolvedAgainstTheProblemsFolder) {
  nlohmann::json descriptor = goodDescriptor();
  inlineDrag(descriptor);
  descriptor["system"] = "drag.system.json";  // tests/algorithms/data/drag.system.json
  const Problem problem = parseProblem(descriptor, "case.json", dataPath(""));
  EXPECT_EQ(problem.system.name, "drag_from_file");
  EXPECT_EQ(problem.system.A(3, 3), -0.5);
}

TEST(ProblemLoader, ABuiltInModelWrittenOutIsThatModel) {
  // A resolved descriptor or a copied solution file may spell a built-in model out in full.
  nlohmann::json descriptor = goodDescriptor();
  descriptor["system"] = systemToJson(dynamics::makeSystem("double_integrator_2d"));
  descriptor["state_bounds"] = {{"lower", {0, 0, -2, -2}}, {"upper", {10, 10, 2, 2}}};
  const Problem problem = parseProblem(descriptor, "case.json", dataPath(""));
  EXPECT_EQ(problem.system.name, "double_integrator_2d");
  EXPECT_TRUE(dynamics::Steering(problem.system).graded());
}

TEST(ProblemLoader, ARegisteredSystemIsANameInProblemFiles) {
  // A program that extends btit registers a model once; problem files then name it.
  const auto dragModel = [] {
    dynamics::LtiSystem s = dynamics::makeSystem("double_integrator_2d");
    s.name = "registered_drag_2d";
    s.A(2, 2) = s.A(3, 3) = -0.5;
    return s;
  };
  dynamics::registerSystem({"registered_drag_2d", "a drag model registered by a test", dragModel});
  EXPECT_EQ(dynamics::systemNames().back(), "registered_drag_2d");
  nlohmann::json descriptor = goodDescriptor();
  descriptor["system"] = "registered_drag_2d";
  const Problem problem = parseProblem(descriptor, "case.json", dataPath(""));
  EXPECT_EQ(problem.system.A(3, 3), -0.5);
  EXPECT_FALSE(dynamics::Steering(problem.system).graded());
  // The same name on other matrices is refused, as for the built-in models.
  descriptor["system"] = systemToJson(dynamics::makeSystem("double_integrator_2d"));
  descriptor["system"]["name"] = "registered_drag_2d";
  descriptor["state_bounds"] = {{"lower", {0, 0, -2, -2}}, {"upper", {10, 10, 2, 2}}};
  const std::string refused = errorOf(descriptor);
  EXPECT_NE(refused.find("system.name"), std::string::npos) << refused;

  const auto messageOf = [](dynamics::SystemEntry entry) -> std::string {
    try {
      dynamics::registerSystem(std::move(entry));
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_NE(messageOf({"registered_drag_2d", "again", dragModel}).find("the name is taken"),
            std::string::npos);
  EXPECT_NE(messageOf({"other_name", "misnamed", dragModel}).find("got 'registered_drag_2d'"),
            std::string::npos);
  const auto uncontrollable = [] {
    dynamics::LtiSystem s = dynamics::makeSystem("double_integrator_2d");
    s.name = "stuck_2d";
    s.B.setZero();
    return s;
  };
  EXPECT_NE(messageOf({"stuck_2d", "no input reaches it", uncontrollable}).find("controllable"),
            std::string::npos);
  EXPECT_NE(messageOf({"two words", "bad name", dragModel}).find("one word"), std::string::npos);
  EXPECT_EQ(dynamics::systemNames().back(), "registered_drag_2d");
}

struct BadCase {
  const char* name;
  std::function<void(nlohmann::json&)> edit;
  const char* expected;  // substrings that the message must contain, separated by '|'
};

void PrintTo(const BadCase& c, std::ostream* out) {
  *out << c.name;
}

class ProblemLoaderBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(ProblemLoaderBadInput, ErrorNamesFieldAndValue) {
  nlohmann::json descriptor = goodDescriptor();
  GetParam().edit(descriptor);
  const std::string message = errorOf(descriptor);
  ASSERT_FALSE(message.empty()) << "accepted";
  EXPECT_EQ(message.rfind("case.json", 0), 0u) << message;
  std::string expected = GetParam().expected;
  std::size_t begin = 0;
  while (begin <= expected.size()) {
    const auto end = std::min(expected.find('|', begin), expected.size());
    EXPECT_NE(message.find(expected.substr(begin, end - begin)), std::string::npos)
        << "'" << expected.substr(begin, end - begin) << "' missing from: " << message;
    begin = end + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ProblemLoaderBadInput,
    ::testing::Values(
        BadCase{"MissingSystem", [](nlohmann::json& j) { j.erase("system"); }, "system|missing"},
        BadCase{"MissingGoal", [](nlohmann::json& j) { j.erase("goal"); }, "goal|missing"},
        BadCase{"UnknownKey", [](nlohmann::json& j) { j["colour"] = "red"; }, "colour|unknown key"},
        BadCase{"UnknownSystem", [](nlohmann::json& j) { j["system"] = "unicycle"; },
                "system|unicycle"},
        BadCase{"SystemNotString", [](nlohmann::json& j) { j["system"] = 3; }, "system|3"},
        BadCase{"WorldWrongType", [](nlohmann::json& j) { j["world"] = 7; }, "world|7"},
        BadCase{"StartTooShort",
                [](nlohmann::json& j) {
                  j["start"] = {1.0, 1.0};
                },
                "start|4 entries|2"},
        BadCase{"StartNotNumber", [](nlohmann::json& j) { j["start"][1] = "x"; }, "start[1]|\"x\""},
        BadCase{"GoalNotArray", [](nlohmann::json& j) { j["goal"] = 5; }, "goal|5"},
        BadCase{"StartOutsideVelocityBounds", [](nlohmann::json& j) { j["start"][2] = 3.5; },
                "start[2]|vx|3.5"},
        BadCase{"GoalOutsideWorld", [](nlohmann::json& j) { j["goal"][0] = 11.0; },
                "goal[0]|px|11"},
        BadCase{"StartInCollision",
                [](nlohmann::json& j) {
                  j["start"] = {5.0, 5.0, 0.0, 0.0};
                },
                "start|collision|[5, 5, 0, 0]"},
        BadCase{"GoalGrazesBorder",
                [](nlohmann::json& j) {
                  j["goal"] = {9.9, 9.0, 0.0, 0.0};
                },
                "goal|collision"},
        BadCase{"NonFiniteStart",
                [](nlohmann::json& j) { j["start"][0] = std::numeric_limits<double>::infinity(); },
                "start[0]"},
        BadCase{"WorldDimensionMismatch",
                [](nlohmann::json& j) {
                  j["system"] = "double_integrator_3d";
                  j["start"] = {1, 1, 1, 0, 0, 0};
                  j["goal"] = {9, 9, 1, 0, 0, 0};
                },
                "world|dimension 2|3 position"},
        BadCase{"StateBoundsWrongLength",
                [](nlohmann::json& j) {
                  j["state_bounds"] = {{"lower", {0, 0, -1}}, {"upper", {10, 10, 1, 1}}};
                },
                "state_bounds.lower|4 entries"},
        BadCase{"StateBoundsUnknownKey",
                [](nlohmann::json& j) {
                  j["state_bounds"] = {
                      {"lower", {0, 0, -1, -1}}, {"upper", {10, 10, 1, 1}}, {"mid", 1}};
                },
                "state_bounds.mid|unknown key"},
        BadCase{"StateBoundsInverted",
                [](nlohmann::json& j) {
                  j["state_bounds"] = {{"lower", {0, 0, 1, -1}}, {"upper", {10, 10, -1, 1}}};
                },
                "state_bounds|vx"},
        BadCase{"InlineUnknownKey",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["D"] = 1;
                },
                "system.D|unknown key"},
        BadCase{"InlineMissingMatrix",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"].erase("B");
                },
                "system.B|is missing"},
        BadCase{"InlineANotSquare",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["A"] = {{0, 1, 0}, {0, 0, 1}, {0, 0, 0}, {0, 0, 0}};
                },
                "system.A|square|4 rows of 3"},
        BadCase{"InlineRaggedRow",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["A"][2] = {0, 0, -0.5};
                },
                "system.A[2]|row of 4 numbers"},
        BadCase{"InlineBWrongRows",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["B"] = {{0, 0}, {1, 0}, {0, 1}};
                },
                "system.B|4 rows|got 3"},
        BadCase{"InlineRWrongShape",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["R"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                },
                "system.R|2 rows|2 x 2"},
        BadCase{"InlineEntryNotANumber",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["A"][1][2] = "x";
                },
                "system.A[1][2]|must be a number|\"x\""},
        BadCase{"InlineEntryNotFinite",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["B"][2][0] = std::numeric_limits<double>::infinity();
                },
                "system.B[2][0]|must be finite"},
        BadCase{"InlineRNotSymmetric",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["R"] = {{1, 0.5}, {0, 1}};
                },
                "system|R: must be symmetric"},
        BadCase{"InlineRNotPositiveDefinite",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["R"] = {{1, 0}, {0, -2}};
                },
                "system|R: must be positive definite"},
        BadCase{"InlineNotControllable",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["B"] = {{0, 0}, {0, 0}, {1, 0}, {0, 0}};
                },
                "system|(A, B)|not controllable|eigenvalue"},
        BadCase{"InlinePositionDimensionNotTheWorlds",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["position_dimension"] = 3;
                },
                "world|dimension 2|system 'drag' has 3 position"},
        BadCase{"InlinePositionDimensionOutOfRange",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["position_dimension"] = 5;
                },
                "system.position_dimension|[1, 4]|5"},
        BadCase{"InlineStateNamesWrongLength",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["state_names"] = {"px", "py"};
                },
                "system.state_names|4 names"},
        BadCase{"InlineOffsetWrongLength",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["c"] = {0, -9.81};
                },
                "system.c|4 numbers"},
        BadCase{"InlineWithoutStateBounds",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j.erase("state_bounds");
                },
                "state_bounds|is required|'drag'|not built in"},
        BadCase{"InlineBuiltInNameOnOtherMatrices",
                [](nlohmann::json& j) {
                  inlineDrag(j);
                  j["system"]["name"] = "double_integrator_2d";
                },
                "system.name|built-in model's name|not its matrices"},
        BadCase{"SystemFileNotFound", [](nlohmann::json& j) { j["system"] = "nope.system.json"; },
                "system|\"nope.system.json\" not found"},
        BadCase{"StartOutsideExplicitBounds",
                [](nlohmann::json& j) {
                  j["state_bounds"] = {{"lower", {0, 0, -1, -1}}, {"upper", {10, 10, 1, 1}}};
                  j["start"][3] = -1.5;
                },
                "start[3]|vy|-1.5"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace btit::algorithms
