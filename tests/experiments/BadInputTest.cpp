// A catalogue of bad inputs to the `btit` command line: each is refused with exit status 2 and
// a short message that names the file or option, the field and the offending value; none
// crashes, hangs, prints "internal error" or is silently replaced by a default.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "CliTestUtil.h"

namespace btit::testing {
namespace {

// A valid problem with its world inline; cases patch the text.
const std::string kWorld =
    R"({"name": "w", "dimension": 2, "bounds": {"lower": [0, 0], "upper": [10, 10]},)"
    R"( "robot": {"radius": 0.1},)"
    R"( "obstacles": [{"type": "box", "center": [5, 5], "size": [1, 1]}]})";
std::string problemWith(const std::string& world, const std::string& start = "[1, 1, 0, 0]",
                        const std::string& extra = "") {
  return R"({"system": "double_integrator_2d", "world": )" + world + R"(, "start": )" + start +
         R"(, "goal": [9, 9, 0, 0])" + extra + "}";
}
const std::string kProblem = problemWith(kWorld);
// A valid experiment descriptor over that problem; cases add or replace keys.
std::string descriptorWith(const std::string& keys) {
  return R"({"problem": )" + kProblem + R"(, "planners": [{"planner": "bitstar"}])" + keys + "}";
}

struct BadInput {
  std::string name;                          // what is wrong
  std::map<std::string, std::string> files;  // written into a scratch folder first
  std::string args;                          // {S} stands for the scratch folder
  std::vector<std::string> named;            // each must appear in the message
};

void PrintTo(const BadInput& c, std::ostream* out) {
  *out << c.name;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

const std::string kPlan = "plan {S}/p.json --planner bitstar --time 0.05 ";
const std::string kDeep = std::string(100000, '[') + std::string(100000, ']');
// An array of 100,000 ones (600 kB).
const std::string kHugeArray = [] {
  std::string array = "[1";
  for (int i = 1; i < 100000; ++i) array += ", 1";
  return array + "]";
}();

std::vector<BadInput> catalogue() {
  const auto plan = [](const std::string& name, const std::string& problem,
                       std::vector<std::string> named) {
    return BadInput{name,
                    {{"p.json", problem}},
                    "plan {S}/p.json --planner bitstar --time 0.05",
                    std::move(named)};
  };
  const auto option = [](const std::string& name, const std::string& args,
                         std::vector<std::string> named) {
    return BadInput{name, {{"p.json", kProblem}}, kPlan + args, std::move(named)};
  };
  const auto validate = [](const std::string& name, const std::string& descriptor,
                           std::vector<std::string> named) {
    return BadInput{name, {{"d.json", descriptor}}, "validate {S}/d.json", std::move(named)};
  };
  const auto steer = [](const std::string& name, const std::string& args,
                        std::vector<std::string> named) {
    return BadInput{name, {}, "steer --system double_integrator_2d " + args, std::move(named)};
  };
  return {
      // Problem files.
      {"ProblemMissing", {}, "plan {S}/none.json --planner bitstar", {"none.json", "cannot open"}},
      {"ProblemIsADirectory", {}, "plan {S} --planner bitstar", {"is a directory"}},
      plan("ProblemEmpty", "", {"p.json", "malformed JSON"}),
      plan("ProblemBinary",
           std::string("\x7f"
                       "ELF\x01\x00\xff\xfe",
                       8),
           {"p.json", "malformed"}),
      plan("ProblemNestedTooDeeply", kDeep, {"p.json", "nested deeper"}),
      plan("ProblemNumberOverflowsADouble", problemWith(kWorld, "[1e999, 1, 0, 0]"),
           {"p.json", "1e999"}),
      plan("ProblemUnknownSystem", replaceAll(kProblem, "double_integrator_2d", "quadcopter"),
           {"p.json", "system", "quadcopter"}),
      plan("ProblemStartTooShort", problemWith(kWorld, "[1, 1, 0]"), {"p.json", "start"}),
      plan("ProblemStartNotANumber", problemWith(kWorld, R"([1, "nan", 0, 0])"),
           {"p.json", "start", "nan"}),
      // A wrong-length array in a large file: the message names it without quoting it whole.
      plan("ProblemStartHugeArray", problemWith(kWorld, kHugeArray), {"p.json", "start", "100000"}),
      plan("ProblemStartOutsideBounds", problemWith(kWorld, "[11, 1, 0, 0]"), {"p.json", "start"}),
      plan("ProblemStartOnTheBoundWithABody", problemWith(kWorld, "[0, 1, 0, 0]"),
           {"p.json", "start"}),
      plan("ProblemStartInAnObstacle", problemWith(kWorld, "[5, 5, 0, 0]"), {"p.json", "start"}),
      plan("ProblemStartTooFast", problemWith(kWorld, "[1, 1, 3, 0]"), {"p.json", "start"}),
      plan("ProblemStateBoundsReversed",
           problemWith(kWorld, "[1, 1, 0, 0]",
                       R"(, "state_bounds": {"lower": [0, 0, 2, -2], "upper": [10, 10, -2, 2]})"),
           {"p.json", "state_bounds"}),
      plan("ProblemWorldFileMissing", problemWith(R"("no_world.json")"), {"no_world.json"}),
      // Worlds (inline in the problem).
      plan("WorldNegativeBoxSize", problemWith(replaceAll(kWorld, "[1, 1]", "[1, -1]")),
           {"p.json", "size", "-1"}),
      plan("WorldDimensionFour",
           problemWith(replaceAll(kWorld, R"("dimension": 2)", R"("dimension": 4)")),
           {"p.json", "dimension", "4"}),
      plan(
          "WorldWithoutBounds",
          problemWith(replaceAll(kWorld, R"("bounds": {"lower": [0, 0], "upper": [10, 10]},)", "")),
          {"p.json", "bounds"}),
      plan("WorldSpanBeyondDoubleRange",
           problemWith(replaceAll(kWorld, R"("lower": [0, 0], "upper": [10, 10])",
                                  R"("lower": [-1e308, 0], "upper": [1e308, 10])")),
           {"p.json", "bounds.upper[0]", "1e+308"}),
      plan("WorldNegativeRadius", problemWith(replaceAll(kWorld, "0.1}", "-0.1}")),
           {"p.json", "radius", "-0.1"}),
      plan("WorldUnknownObstacleType", problemWith(replaceAll(kWorld, R"("box")", R"("cone")")),
           {"p.json", "type", "cone"}),
      // Options of `btit plan`.
      option("UnknownPlanner", "--planner nosuch", {"--planner", "nosuch"}),
      option("TimeNegative", "--time -1", {"--time", "-1"}),
      option("TimeNotANumber", "--time nan", {"--time", "nan"}),
      option("TimeWithTrailingText", "--time 1.5xyz", {"--time", "1.5xyz"}),
      option("TimeBeyondTheClock", "--time 1e300", {"--time", "1e300"}),
      option("SeedZero", "--seed 0", {"--seed", "0"}),
      option("SeedNegative", "--seed -1", {"--seed", "-1"}),
      option("SeedAbove32Bits", "--seed 4294967296", {"--seed", "4294967296"}),
      option("StatesPerEdgeZero", "--states-per-edge 0", {"--states-per-edge", "0"}),
      option("StatesPerEdgeNotAnInteger", "--states-per-edge 1e6", {"--states-per-edge", "1e6"}),
      option("SetWithoutValue", "--set samples_per_batch", {"--set", "samples_per_batch"}),
      option("SetUnknownParameter", "--set bogus=1", {"bogus"}),
      // Planner parameters, checked by btit against their declared type and range before OMPL
      // parses them with stoul/stoi/stod (which keep whatever prefix parses).
      option("SetUnsignedNegative", "--set samples_per_batch=-1", {"samples_per_batch", "'-1'"}),
      option("SetIntegerWithTrailingText", "--set samples_per_batch=5abc",
             {"samples_per_batch", "'5abc'", "integer"}),
      option("SetIntegerFractional", "--set samples_per_batch=2.5", {"samples_per_batch", "'2.5'"}),
      option("SetIntegerBeyondItsRange", "--set samples_per_batch=1e12",
             {"samples_per_batch", "'1e12'", "1000000"}),
      option("SetBooleanAsAWord", "--set use_k_nearest=yes", {"use_k_nearest", "'yes'"}),
      option("SetRealNotANumber", "--set rewire_factor=nan", {"rewire_factor", "'nan'"}),
      option("SetRealBelowItsRange", "--set rewire_factor=0.5", {"rewire_factor", "'0.5'"}),
      option("SetRealOverflowsADouble", "--set rewire_factor=1e999", {"rewire_factor", "'1e999'"}),
      {"SetAitstarEmptyBatch",
       {{"p.json", kProblem}},
       "plan {S}/p.json --planner aitstar --time 0.05 --set samples_per_batch=0",
       {"aitstar", "samples_per_batch", "'0'", "[1, 1000]"}},
      {"SetBtitstarUnknownMode",
       {{"p.json", kProblem}},
       "plan {S}/p.json --planner btitstar --time 0.05 --set edge_evaluation=sometimes",
       {"edge_evaluation", "sometimes", "eager", "lazy"}},
      option("OutInAMissingFolder", "--out {S}/no/such/dir/s.json", {"--out", "no/such/dir"}),
      option("OutIsADirectory", "--out {S}", {"--out", "is a directory"}),
      option("UnknownOption", "--frobnicate", {"--frobnicate"}),
      option("OptionWithoutValue", "--seed", {"--seed"}),
      // `btit steer`.
      {"SteerUnknownSystem", {}, "steer --system quadcopter --from 0 --to 1", {"quadcopter"}},
      steer("SteerWrongLength", "--from 0,0,0 --to 1,2,0,0", {"--from", "0,0,0"}),
      steer("SteerNotANumber", "--from 0,0,0,0 --to nan,0,0,0", {"--to", "nan"}),
      steer("SteerFarBeyondDoublePrecision", "--from 0,0,0,0 --to 1e200,0,0,0", {"1e200"}),
      steer("SteerStatesBelowResolution", "--from 0,0,0,0 --to 1e-170,0,0,0", {"1e-170"}),
      steer("SteerAtOutsideTheMotion", "--from 0,0,0,0 --to 1,0,0,0 --at 99", {"--at", "99"}),
      // Fuzz findings (tests/fuzz/regressions/steering/): states drifting at 2e6 m/s exactly
      // into each other printed c* = 0.984 < tau* = 1 (crash-65b62c4f); quadrotor states 1e-300
      // apart printed an infinite control at t = 0 (crash-c89cb7cd).
      steer("SteerCostCancelsBelowTau",
            "--from 2.3763653171290597e-212,-2.9769054565245296e-309,2261634.5098038912,"
            "2261634.5098039214 --to 2261634.5098039214,2261634.5098039214,2261634.5098039214,"
            "2261634.5098039214",
            {"cancels beyond double precision", "< tau"}),
      {"SteerQuadrotorTermsBelowResolution",
       {},
       "steer --system linearized_quadrotor --from 0,2.0755500155532431e-317,"
       "2.9840565810449142e-315,0,1.791358289993493e-307,2.7516420536594796e-135,0,"
       "1.4754501984055409e-314,0,0 --to 0,6.3659873728958169e-314,0,0,0,0,0,0,0,0 --at 0",
       {"outside what steering resolves"}},
      // Fuzz finding (tests/fuzz/regressions/cli/crash-93e7c14a-reconstructed): a system file name
      // longer
      // than the file system's NAME_MAX made the existence check throw filesystem_error, so
      // btit ended in "internal error" instead of naming the option.
      {"SteerSystemFileNameTooLong",
       {},
       "steer --system " + std::string(300, '0') + ".json --from 0 --to 1",
       {"system file", "not found", "File name too long"}},
      // Experiment descriptors (`btit validate`, the same checks as `btit run`).
      {"DescriptorMissing", {}, "validate {S}/none.json", {"none.json"}},
      {"DescriptorIsADirectory", {}, "validate {S}", {"is a directory"}},
      validate("DescriptorNestedTooDeeply", kDeep, {"d.json", "nested deeper"}),
      validate("DescriptorTrialsZero", descriptorWith(R"(, "trials": 0)"), {"trials", "0"}),
      validate("DescriptorTrialsFractional", descriptorWith(R"(, "trials": 1.5)"),
               {"trials", "1.5"}),
      validate("DescriptorTimeBeyondTheClock", descriptorWith(R"(, "time": 1e300)"),
               {"d.json", "time", "1e+300"}),
      validate("DescriptorCostResolutionTiny", descriptorWith(R"(, "cost_resolution": 1e-12)"),
               {"d.json", "cost_resolution", "1e-12"}),
      validate("DescriptorUnknownKey", descriptorWith(R"(, "trails": 3)"), {"d.json", "trails"}),
      validate("DescriptorSeedNegative", descriptorWith(R"(, "seed": -1)"), {"seed", "-1"}),
      validate(
          "DescriptorParameterNegative",
          R"({"problem": )" + kProblem +
              R"(, "planners": [{"planner": "bitstar", "parameters": {"samples_per_batch": -1}}]})",
          {"d.json", "planners[0]", "samples_per_batch", "'-1'"}),
      validate(
          "DescriptorParameterWrongType",
          R"({"problem": )" + kProblem +
              R"(, "planners": [{"planner": "btitstar", "parameters": {"inflation": "high"}}]})",
          {"d.json", "planners[0]", "inflation", "'high'"}),
      validate("DescriptorNumberOverflowsADouble", descriptorWith(R"(, "time": 1e999)"),
               {"d.json", "1e999"}),
      {"ExportOfAFolderThatIsNoResults", {}, "export-ompl {S} -o {S}/x.log", {"descriptor.json"}},
  };
}

class BadInputs : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputs, ExitTwoNamingWhatIsWrong) {
  const BadInput& c = GetParam();
  const ScratchDirectory scratch;
  for (const auto& [name, text] : c.files) {
    writeText(scratch / name, text);
  }
  const CommandResult run = runBtit(replaceAll(c.args, "{S}", scratch.path()));
  EXPECT_EQ(run.status, 2) << run.err << run.out;
  EXPECT_NE(run.err.find("error: "), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("internal error"), std::string::npos) << run.err;
  EXPECT_LT(run.err.size(), 2000u) << "a message should be short";
  for (const std::string& part : c.named) {
    EXPECT_NE(run.err.find(replaceAll(part, "{S}", scratch.path())), std::string::npos)
        << "message does not name '" << part << "': " << run.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(catalogue()),
                         [](const auto& info) { return info.param.name; });

TEST(BadInputs, CatalogueHasAtLeastFortyCases) {
  EXPECT_GE(catalogue().size(), 40u);
}

}  // namespace
}  // namespace btit::testing
