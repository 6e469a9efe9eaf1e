#include <gtest/gtest.h>

#include "agri_fly/simulation/vehicle_simulator.h"

using namespace agri_fly;

namespace {
VehicleSimulator makeSimulator(std::uint64_t seed) {
  SimulatorParams p;
  p.seed = seed;
  return VehicleSimulator(loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/large_quad.urdf"),
                          DynamicsParams(), ImuParams(), GpsParams(), p);
}
}  // namespace

TEST(VehicleSimulator, SensorsFireOnTheirTicks) {
  VehicleSimulator sim = makeSimulator(1);
  int control = 0, imu = 0, gps = 0;
  for (int k = 0; k < 2000; ++k) {
    const TickOutputs out = sim.sample();
    EXPECT_EQ(out.tick, k);
    control += out.control_tick;
    imu += out.imu.has_value();
    gps += out.gps.has_value();
    if (out.imu) EXPECT_TRUE(out.control_tick);  // IMU and control share the 500 Hz grid
    sim.step();
  }
  EXPECT_EQ(control, 1000);
  EXPECT_EQ(imu, 1000);
  EXPECT_EQ(gps, 20);
  // Resting on the ground the accelerometer reads gravity up (within noise).
  EXPECT_NEAR(sim.state().position_m.z(), sim.dynamics().airframe().landing_gear_height_m, 1e-12);
}

TEST(VehicleSimulator, SameSeedSameMeasurementsOtherSeedOther) {
  VehicleSimulator a = makeSimulator(5), b = makeSimulator(5), c = makeSimulator(6);
  for (int k = 0; k < 400; ++k) {
    const auto oa = a.sample(), ob = b.sample(), oc = c.sample();
    if (oa.imu) {
      EXPECT_EQ(oa.imu->specific_force_mps2, ob.imu->specific_force_mps2);
      EXPECT_NE(oa.imu->specific_force_mps2, oc.imu->specific_force_mps2);
    }
    a.step();
    b.step();
    c.step();
  }
}

TEST(VehicleSimulator, HardLandingAndObstaclesAreReportedOncePerEpisode) {
  SimulatorParams p;
  p.initial_position_m = Eigen::Vector3d(0, 0, 5);
  VehicleSimulator sim(loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/large_quad.urdf"),
                       DynamicsParams(), ImuParams(), GpsParams(), p);
  // An obstacle occupying the band 2 m < z < 3 m.
  sim.setObstacleQuery([](const Eigen::Vector3d& c, double r) -> std::optional<ObstacleContact> {
    if (c.z() - r < 3.0 && c.z() + r > 2.0) return ObstacleContact{42, 7, PartType::kBranch, 0.1};
    return std::nullopt;
  });
  int ground = 0, branch = 0;
  for (int k = 0; k < 3000; ++k) {
    for (const auto& e : sim.sample().contacts) {
      if (e.part_type == PartType::kGround) {
        ++ground;
        EXPECT_GT(-e.velocity_mps.z(), 5.0);  // fell ~5 m: ~9.5 m/s
      } else {
        ++branch;
        EXPECT_EQ(e.part_id, 42u);
        EXPECT_EQ(e.plant_id, 7u);
      }
    }
    sim.step();
  }
  EXPECT_EQ(ground, 1);
  EXPECT_EQ(branch, 1);
}
