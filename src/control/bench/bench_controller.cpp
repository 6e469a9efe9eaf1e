// Controller ticks per second on one core: the full cascade (trajectory evaluation, position,
// attitude and rate loops, mixer) on a varying state. Prints "bench_controller: <n> ticks/s" last.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "agri_fly/control/cascaded_controller.h"

int main(int argc, char** argv) {
  using namespace agri_fly;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_controller <airframe.urdf> [ticks]\n");
    return 2;
  }
  const AirframeParams airframe = loadAirframeUrdf(argv[1]);
  const long ticks = argc > 2 ? std::atol(argv[2]) : 2000000;
  CascadedController controller(ControllerParams(), airframe);
  // 200 quintic segments of 0.1 s, about as many as the interpolated figure-8 demo.
  std::vector<PolynomialSegment> segments;
  Eigen::Vector3d p(0, 0, 2);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q = p + Eigen::Vector3d(0.1 * std::cos(0.1 * k), 0.1 * std::sin(0.1 * k), 0.0);
    segments.push_back(PolynomialTrajectory::quinticRestToRest(p, q, 0.0, 0.01 * k, 0.1));
    p = q;
  }
  controller.setTrajectory(PolynomialTrajectory(0.0, segments));
  RigidBodyState s;
  double checksum = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < ticks; ++i) {
    const double t = std::fmod(i * 0.002, 20.0);
    s.position_m = Eigen::Vector3d(0.01 * std::sin(t), 0.01 * std::cos(t), 2.0);
    s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * std::sin(3 * t), Eigen::Vector3d::UnitX()));
    s.angular_velocity_radps = Eigen::Vector3d(0.1 * std::cos(3 * t), 0.0, 0.0);
    checksum += controller.update(t, s).mixer.rotor_speeds_radps[0];
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("ticks: %ld in %.3f s (checksum %.3f)\n", ticks, seconds, checksum);
  std::printf("bench_controller: %.0f ticks/s\n", ticks / seconds);
  return 0;
}
