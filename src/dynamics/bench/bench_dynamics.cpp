// Dynamics core steps per second on one core: the large quad hovering with a slowly varying
// command, RK4 at 1 ms. Prints "bench_dynamics: <steps/s> steps/s" last.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "agri_fly/dynamics/quadcopter_dynamics.h"

int main(int argc, char** argv) {
  using namespace agri_fly;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_dynamics <airframe.urdf> [steps]\n");
    return 2;
  }
  const AirframeParams a = loadAirframeUrdf(argv[1]);
  const long steps = argc > 2 ? std::atol(argv[2]) : 5000000;
  QuadcopterDynamics dyn(a, DynamicsParams());
  RigidBodyState s;
  s.position_m.z() = 100.0;
  const double w = a.hoverRotorSpeed_radps(kGravity);
  dyn.reset(s, Eigen::VectorXd::Constant(4, w));
  Eigen::VectorXd cmd(4);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < steps; ++i) {
    const double d = 5.0 * std::sin(i * 1e-3);
    cmd << w + d, w + d, w - d, w - d;  // a yaw wobble: the vehicle stays airborne
    dyn.setRotorSpeedCommands(cmd);
    dyn.step(0.001);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("steps: %ld in %.3f s (final z %.3f m)\n", steps, seconds, dyn.state().position_m.z());
  std::printf("bench_dynamics: %.0f steps/s\n", steps / seconds);
  return 0;
}
