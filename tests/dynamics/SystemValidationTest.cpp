// Bad models and bad states are refused with a message that names what is wrong.
#include <gtest/gtest.h>

#include "common/Error.h"
#include "dynamics/Steering.h"

namespace btit::dynamics {
namespace {

void expectRejected(const LtiSystem& system, const std::string& fragment) {
  try {
    const Steering steering(system);
    FAIL() << "accepted a system that should fail with '" << fragment << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(SystemValidation, BuiltInModelsAreValid) {
  for (const auto& name : systemNames()) EXPECT_NO_THROW(Steering{makeSystem(name)}) << name;
}

TEST(SystemValidation, UnknownSystemNameIsNamed) {
  try {
    makeSystem("double_integrator_4d");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("double_integrator_4d"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("linearized_quadrotor"), std::string::npos);
  }
}

TEST(SystemValidation, WrongShapedMatricesAreRejected) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.B = Eigen::MatrixXd::Zero(3, 2);
  expectRejected(s, "B: expected a 4x2 matrix, got 3x2");
  s = makeSystem("double_integrator_2d");
  s.R = Eigen::MatrixXd::Identity(3, 3);
  expectRejected(s, "R: expected a 2x2 matrix, got 3x3");
  s = makeSystem("double_integrator_2d");
  s.c = Eigen::VectorXd::Zero(2);
  expectRejected(s, "c: expected a 4x1 matrix");
}

TEST(SystemValidation, NonFiniteEntriesAreRejected) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.A(0, 2) = std::numeric_limits<double>::quiet_NaN();
  expectRejected(s, "A(0,2): must be finite");
}

TEST(SystemValidation, UncontrollableSystemIsRejected) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.B(3, 1) = 0.0;  // y axis has no input
  expectRejected(s, "not controllable");
}

TEST(SystemValidation, NonPositiveDefiniteWeightIsRejected) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.R(1, 1) = -1.0;
  expectRejected(s, "R: must be positive definite");
  s = makeSystem("double_integrator_2d");
  s.R(0, 1) = 0.5;
  expectRejected(s, "R: must be symmetric");
}

TEST(SystemValidation, NonNilpotentAndUngradedSystemsAreAccepted) {
  // Damping (A not nilpotent) and a fully actuated double integrator (nilpotent, but p is both
  // actuated and the integral of v): both valid, both solved by the general method.
  LtiSystem s = makeSystem("double_integrator_2d");
  s.A(2, 2) = -0.1;
  EXPECT_FALSE(Steering(s).graded());
  s = makeSystem("double_integrator_2d");
  s.B = Eigen::MatrixXd::Identity(4, 4);
  s.R = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_FALSE(Steering(s).graded());
}

TEST(SystemValidation, ControllabilityIsTestedAtEveryEigenvalueWithAScaleFreeTolerance) {
  // Two identical oscillators driven by one input: controllable in neither mode's subspace.
  LtiSystem s = makeSystem("double_integrator_2d");
  s.A(2, 0) = -1.0;
  s.A(3, 1) = -1.0;
  s.B = Eigen::MatrixXd::Zero(4, 2);
  s.B(2, 0) = 1.0;
  s.B(3, 0) = 1.0;
  expectRejected(s, "not controllable: [A - lambda I, B] is rank-deficient at the eigenvalue");
  // Different frequencies make it controllable, also when every entry is scaled by 1e6.
  s.A(3, 1) = -2.0;
  EXPECT_NO_THROW(Steering{s});
  s.A *= 1e6;
  s.B *= 1e6;
  EXPECT_NO_THROW(Steering{s});
  // A mode whose input gain is 1e-12 of the rest counts as uncontrollable.
  s = makeSystem("double_integrator_2d");
  s.B(3, 1) = 1e-12;
  expectRejected(s, "not controllable");
}

TEST(SystemValidation, ControllabilityIndexIsTheDepthOfTheChains) {
  EXPECT_EQ(controllabilityIndex(makeSystem("double_integrator_2d")), 2);
  EXPECT_EQ(controllabilityIndex(makeSystem("double_integrator_3d")), 2);
  EXPECT_EQ(controllabilityIndex(makeSystem("linearized_quadrotor")), 4);
  LtiSystem s = makeSystem("double_integrator_2d");
  s.A(2, 2) = s.A(3, 3) = -0.5;  // drag does not change it
  EXPECT_EQ(controllabilityIndex(s), 2);
  s.B = Eigen::MatrixXd::Identity(4, 4);
  s.R = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_EQ(controllabilityIndex(s), 1);
  s = makeSystem("double_integrator_2d");
  s.B(3, 1) = 0.0;  // uncontrollable: n + 1
  EXPECT_EQ(controllabilityIndex(s), 5);
}

TEST(SystemValidation, StatesOfWrongLengthOrNonFiniteAreRejected) {
  const Steering steering(makeSystem("linearized_quadrotor"));
  const Eigen::VectorXd good = Eigen::VectorXd::Zero(10);
  try {
    steering.solve(Eigen::VectorXd::Zero(4), good);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("x0: expected 10 values"), std::string::npos);
  }
  Eigen::VectorXd bad = good;
  bad(6) = std::numeric_limits<double>::infinity();
  try {
    steering.solve(good, bad);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("x1[6] (r1): must be finite"), std::string::npos);
  }
  bad(6) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(steering.solve(good.data(), bad.data()), InputError);
}

}  // namespace
}  // namespace btit::dynamics
