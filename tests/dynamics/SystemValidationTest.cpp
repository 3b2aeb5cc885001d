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

TEST(SystemValidation, NonNilpotentDriftIsRejected) {
  LtiSystem s = makeSystem("double_integrator_2d");
  s.A(2, 2) = -0.1;  // damping
  expectRejected(s, "nilpotent");
}

TEST(SystemValidation, UngradedNilpotentSystemIsRejectedClearly) {
  // Fully actuated double integrator: nilpotent and controllable, but p is both actuated and
  // the integral of v, so the Gramian is not weight-homogeneous.
  LtiSystem s = makeSystem("double_integrator_2d");
  s.B = Eigen::MatrixXd::Identity(4, 4);
  s.R = Eigen::MatrixXd::Identity(4, 4);
  expectRejected(s, "graded chain-of-integrators");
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
