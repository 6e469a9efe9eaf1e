#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/dynamics/airframe.h"

using namespace agri_fly;

namespace {
std::string readModel(const std::string& name) {
  std::ifstream in(std::string(AGRI_FLY_SOURCE_DIR) + "/models/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The ConfigError key raised by parsing `xml`, or "<none>".
std::string errorKey(const std::string& xml, std::string* reason = nullptr) {
  try {
    parseAirframeUrdf(xml, "test.urdf");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "test.urdf");
    if (reason) *reason = e.reason();
    return e.key();
  }
  return "<none>";
}
}  // namespace

TEST(Airframe, LargeQuadMatchesReferenceNumbers) {
  const AirframeParams a = loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/large_quad.urdf");
  EXPECT_DOUBLE_EQ(a.mass_kg, 0.76);
  EXPECT_DOUBLE_EQ(a.inertia_kgm2(0, 0), 4.406e-3);
  EXPECT_DOUBLE_EQ(a.inertia_kgm2(2, 2), 8.611e-3);
  ASSERT_EQ(a.rotors.size(), 4u);
  int spin_sum = 0;
  for (const auto& r : a.rotors) {
    EXPECT_NEAR(std::hypot(r.position_m.x(), r.position_m.y()), 0.166, 1e-4);
    EXPECT_DOUBLE_EQ(r.thrust_coefficient, 7.64e-6);
    EXPECT_NEAR(r.torque_coefficient / r.thrust_coefficient, 0.014, 1e-9);
    EXPECT_DOUBLE_EQ(r.time_constant_up_s, 0.02);
    spin_sum += r.spin_direction;
  }
  EXPECT_EQ(spin_sum, 0);  // two CCW and two CW: yaw balanced at equal speeds
  EXPECT_DOUBLE_EQ(a.linear_drag_N_per_mps, 0.1286);
  EXPECT_EQ(a.validate(), "");
}

TEST(Airframe, MiniQuadMatchesReferenceNumbers) {
  const AirframeParams a = loadAirframeUrdf(std::string(AGRI_FLY_SOURCE_DIR) + "/models/mini_quad.urdf");
  EXPECT_DOUBLE_EQ(a.mass_kg, 0.142);
  EXPECT_DOUBLE_EQ(a.inertia_kgm2(2, 2), 158.6e-6);
  EXPECT_NEAR(a.rotors[0].maxThrust_N(), 2.2, 0.05);
  EXPECT_DOUBLE_EQ(a.rotors[0].time_constant_up_s, 0.0);  // instant motors
}

TEST(Airframe, BadUrdfsNameTheElement) {
  const std::string good = readModel("large_quad.urdf");
  ASSERT_EQ(errorKey(good), "<none>");
  std::string reason;
  EXPECT_EQ(errorKey(std::regex_replace(good, std::regex("mass value=\"0.76\""), "mass value=\"0\""), &reason),
            "link[base_link]/inertial/mass");
  EXPECT_EQ(reason, "must be positive");
  // A missing rotor: drop rotor_3's link and joint; its extension element now names nothing.
  std::string no_rotor = std::regex_replace(good, std::regex("<joint name=\"rotor_3_joint\"[^\n]*\n"), "");
  no_rotor = std::regex_replace(no_rotor, std::regex("<link name=\"rotor_3\">[\\s\\S]*?</link>\n"), "");
  EXPECT_EQ(errorKey(no_rotor, &reason), "agri_fly_rotor[rotor_3_joint]");
  EXPECT_EQ(reason, "names no rotor_<i>_joint of this URDF");
  // ... and with its extension gone too, the airframe has only three rotors.
  const std::string three =
      std::regex_replace(no_rotor, std::regex("<agri_fly_rotor joint=\"rotor_3_joint\"[^\n]*\n"), "");
  errorKey(three, &reason);
  EXPECT_EQ(reason, "needs at least 4 rotors, found 3");
  EXPECT_EQ(errorKey(std::regex_replace(good, std::regex("time_constant_up=\"0.02\""), "time_constant_up=\"-0.02\"")),
            "agri_fly_rotor[rotor_0_joint]@time_constant_up");
  EXPECT_EQ(errorKey(std::regex_replace(good, std::regex("linear_drag=\"0.1286\""), "linear_drag=\"fast\"")),
            "agri_fly_airframe@linear_drag");
  EXPECT_EQ(errorKey(std::regex_replace(good, std::regex("<inertial>.*</inertial>"), "")), "link[base_link]/inertial");
  EXPECT_EQ(errorKey("not xml at all"), "");
  try {
    loadAirframeUrdf("/nonexistent.urdf");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent.urdf: cannot open file");
  }
}
