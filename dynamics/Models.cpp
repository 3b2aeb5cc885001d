// The built-in models of docs/ARCHITECTURE.md ("Systems"), with the paper's state bounds.
#include "common/Error.h"
#include "common/Text.h"
#include "dynamics/LtiSystem.h"

namespace btit::dynamics {

namespace {

// Per axis p' = v, v' = u, R = I. Positions default to the paper's DI lab (14 x 8 m; 4 m high
// in 3D); a problem descriptor replaces them with its world's bounds.
LtiSystem doubleIntegrator(int dimension) {
  const int n = 2 * dimension;
  LtiSystem s;
  s.name = dimension == 2 ? "double_integrator_2d" : "double_integrator_3d";
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, dimension);
  for (int axis = 0; axis < dimension; ++axis) {
    s.A(axis, dimension + axis) = 1.0;
    s.B(dimension + axis, axis) = 1.0;
  }
  s.c = Eigen::VectorXd::Zero(n);
  s.R = Eigen::MatrixXd::Identity(dimension, dimension);
  const double positionUpper[3] = {14.0, 8.0, 4.0};
  const char* axisNames[3] = {"x", "y", "z"};
  s.lower.resize(n);
  s.upper.resize(n);
  for (int axis = 0; axis < dimension; ++axis) {
    s.lower(axis) = 0.0;
    s.upper(axis) = positionUpper[axis];
    s.lower(dimension + axis) = -2.0;
    s.upper(dimension + axis) = 2.0;
    s.stateNames.push_back(std::string("p") + axisNames[axis]);
  }
  for (int axis = 0; axis < dimension; ++axis)
    s.stateNames.push_back(std::string("v") + axisNames[axis]);
  s.positionDimension = dimension;
  return s;
}

// State [p(3), v(3), r(2), w(2)], input [thrust deviation, tau1, tau2] (Webb and van den Berg):
// p' = v; vx' = g r2; vy' = -g r1; vz' = u1 / m; r' = w; w_i' = (l / I) u_(i+1).
LtiSystem linearizedQuadrotor() {
  constexpr double g = 9.81;
  constexpr double mass = 0.26;
  constexpr double arm = 0.125;
  const double inertia = mass / 12.0 * (0.1 * 0.1 + 0.3897 * 0.3897);
  LtiSystem s;
  s.name = "linearized_quadrotor";
  s.A = Eigen::MatrixXd::Zero(10, 10);
  s.B = Eigen::MatrixXd::Zero(10, 3);
  for (int axis = 0; axis < 3; ++axis) s.A(axis, 3 + axis) = 1.0;
  s.A(3, 7) = g;   // vx' = g r2
  s.A(4, 6) = -g;  // vy' = -g r1
  s.A(6, 8) = 1.0;
  s.A(7, 9) = 1.0;
  s.B(5, 0) = 1.0 / mass;
  s.B(8, 1) = arm / inertia;
  s.B(9, 2) = arm / inertia;
  s.c = Eigen::VectorXd::Zero(10);
  s.R = Eigen::Vector3d(10.0, 20.0, 20.0).asDiagonal();
  s.lower.resize(10);
  s.upper.resize(10);
  s.lower << 0, 0, 0, -2.5, -2.5, -2.5, -1.5, -1.5, -4, -4;
  s.upper << 18, 10, 8, 2.5, 2.5, 2.5, 1.5, 1.5, 4, 4;
  s.stateNames = {"px", "py", "pz", "vx", "vy", "vz", "r1", "r2", "w1", "w2"};
  s.positionDimension = 3;
  return s;
}

LtiSystem doubleIntegrator2d() {
  return doubleIntegrator(2);
}
LtiSystem doubleIntegrator3d() {
  return doubleIntegrator(3);
}

// The registry, built-in models first. Adding a built-in model is its factory above and one
// entry here (docs/EXTENDING.md, "A system").
Registry<SystemEntry>& registry() {
  static Registry<SystemEntry> models(
      "system", "system",
      {
          {"double_integrator_2d",
           "planar double integrator [px, py, vx, vy], acceleration input, R = I (the paper's DI)",
           doubleIntegrator2d},
          {"double_integrator_3d",
           "spatial double integrator [p(3), v(3)], acceleration input, R = I", doubleIntegrator3d},
          {"linearized_quadrotor",
           "quadrotor linearized about hover [p(3), v(3), r(2), w(2)], thrust and two torques, "
           "R = diag(10, 20, 20) (Webb and van den Berg; the paper's LQ)",
           linearizedQuadrotor},
      });
  return models;
}

}  // namespace

const Registry<SystemEntry>& systems() {
  return registry();
}

void registerSystem(SystemEntry entry) {
  registry().checkName(entry);
  if (!entry.create) {
    throw InputError(
        describeInput("system", "", "cannot register system '" + entry.name + "': no create()"));
  }
  const LtiSystem sample = entry.create();
  if (sample.name != entry.name) {
    throw InputError(describeInput("system", "",
                                   "cannot register system '" + entry.name +
                                       "': its create() must build a system named '" + entry.name +
                                       "', got '" + sample.name + "'"));
  }
  try {
    sample.validate();
  } catch (const InputError& error) {
    throw InputError(describeInput("system", "",
                                   "cannot register system '" + entry.name + "': " + error.what()));
  }
  registry().add(std::move(entry));
}

LtiSystem makeSystem(const std::string& name) {
  if (const SystemEntry* entry = systems().lookup(name)) return entry->create();
  throw InputError("unknown system '" + name + "' (known: " + joined(systemNames()) + ")");
}

std::vector<std::string> systemNames() {
  return systems().names();
}

}  // namespace btit::dynamics
