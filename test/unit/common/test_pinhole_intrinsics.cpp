// PinholeIntrinsics: projection round trips and the field of view against its closed form.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "agri_fly/common/pinhole_intrinsics.h"

namespace agri_fly {
namespace {

TEST(PinholeIntrinsics, DeprojectThenProjectIsTheIdentity) {
  PinholeIntrinsics k;
  k.fx_px = 300.0;
  k.fy_px = 310.0;
  k.cx_px = 321.25;
  k.cy_px = 238.75;
  for (const double u : {-0.5, 0.0, 100.25, 639.5})
    for (const double v : {-0.5, 17.0, 479.5}) {
      const Eigen::Vector3d p = k.deproject(u, v, 4.5);
      EXPECT_DOUBLE_EQ(p.z(), 4.5);
      EXPECT_NEAR((k.project(p) - Eigen::Vector2d(u, v)).norm(), 0.0, 1e-12);
      EXPECT_NEAR(k.rayDirection(u, v).norm(), 1.0, 1e-15);
      EXPECT_NEAR(k.rayDirection(u, v).cross(p).norm(), 0.0, 1e-12);
    }
}

TEST(PinholeIntrinsics, HorizontalFovRoundTripAndAspect) {
  PinholeIntrinsics k;
  k.width_px = 160;
  k.height_px = 120;
  ASSERT_TRUE(k.setHorizontalFov(90.0));
  EXPECT_DOUBLE_EQ(k.fx_px, 80.0);  // half width / tan(45 deg)
  EXPECT_DOUBLE_EQ(k.cx_px, 79.5);
  EXPECT_NEAR(k.horizontalFovDeg(), 90.0, 1e-12);
  EXPECT_NEAR(k.verticalFovDeg(), 2.0 * std::atan(60.0 / 80.0) * 180.0 / M_PI, 1e-12);
  EXPECT_FALSE(k.setHorizontalFov(180.0));
  EXPECT_DOUBLE_EQ(k.fx_px, 80.0);
}

TEST(PinholeIntrinsics, ValidateNamesTheProblem) {
  EXPECT_EQ(PinholeIntrinsics().validate(), "");
  PinholeIntrinsics k;
  k.width_px = 0;
  EXPECT_EQ(k.validate(), "resolution 0x480 must be positive");
  k = PinholeIntrinsics();
  k.fy_px = std::nan("");
  EXPECT_NE(k.validate().find("focal lengths"), std::string::npos);
  k = PinholeIntrinsics();
  k.cx_px = INFINITY;
  EXPECT_EQ(k.validate(), "principal point must be finite");
}

}  // namespace
}  // namespace agri_fly
