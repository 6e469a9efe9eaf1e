// skew and yawOf against their definitions: the cross product and a rotation about world z.
#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/common/rotation.h"

namespace agri_fly {
namespace {

TEST(Rotation, SkewIsTheCrossProductAndAntisymmetric) {
  const Eigen::Vector3d v(0.3, -1.7, 2.5), w(-4.0, 0.25, 1.5);
  EXPECT_LT((skew(v) * w - v.cross(w)).norm(), 1e-15);
  EXPECT_EQ(skew(v).transpose(), -skew(v));
  EXPECT_EQ(skew(v) * v, Eigen::Vector3d::Zero());
}

TEST(Rotation, YawOfRecoversTheHeadingUnderRollAndPitch) {
  for (int i = -17; i <= 17; ++i) {
    const double yaw = i * 0.18;  // covers (-pi, pi)
    for (const double tilt : {0.0, 0.3, -0.6}) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()));
      EXPECT_NEAR(yawOf(q), yaw, 1e-12) << "yaw " << yaw << " tilt " << tilt;
    }
  }
  EXPECT_NEAR(yawOf(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()))), M_PI, 1e-12);
}

}  // namespace
}  // namespace agri_fly
