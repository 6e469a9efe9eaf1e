// Stamp matching for the lockstep controller: order independence, repeats, stale data.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "agri_fly/common/random.h"
#include "agri_fly/control/control_input_matcher.h"

namespace agri_fly {
namespace {

RigidBodyState stateAt(double x) {
  RigidBodyState s;
  s.position_m.x() = x;
  s.angular_velocity_radps = Eigen::Vector3d(9, 9, 9);  // must be replaced by the gyro
  return s;
}

TEST(ControlInputMatcher, MatchesEachStampOnceInEitherOrder) {
  ControlInputMatcher m;
  MatchedControlInput out;
  EXPECT_EQ(m.addState(2000000, stateAt(1.0), &out), ControlInputStatus::kPending);
  EXPECT_EQ(m.addGyro(2000000, Eigen::Vector3d(0.1, 0.2, 0.3), &out), ControlInputStatus::kReady);
  EXPECT_EQ(out.stamp_ns, 2000000u);
  EXPECT_EQ(out.state.position_m.x(), 1.0);
  EXPECT_EQ(out.state.angular_velocity_radps, Eigen::Vector3d(0.1, 0.2, 0.3));
  // Gyro first this time.
  EXPECT_EQ(m.addGyro(4000000, Eigen::Vector3d(1, 2, 3), &out), ControlInputStatus::kPending);
  EXPECT_EQ(m.addState(4000000, stateAt(2.0), &out), ControlInputStatus::kReady);
  EXPECT_EQ(out.state.position_m.x(), 2.0);
  EXPECT_EQ(out.state.angular_velocity_radps, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.buffered(), 0u);
}

TEST(ControlInputMatcher, ShuffledArrivalGivesTheSamePairsAsInOrder) {
  // Two topics, 50 ticks, the two halves of each tick arriving in random order (the simulator
  // publishes a tick only after the previous one was answered): every stamp pairs its own halves.
  struct Arrival {
    std::uint64_t stamp;
    bool is_state;
  };
  std::vector<Arrival> arrivals;
  for (std::uint64_t k = 1; k <= 50; ++k) {
    arrivals.push_back({k * 2000000, true});
    arrivals.push_back({k * 2000000, false});
  }
  Random rng(5);
  for (std::size_t i = 0; i + 1 < arrivals.size(); i += 2)
    if (rng.bernoulli(0.5)) std::swap(arrivals[i], arrivals[i + 1]);
  ControlInputMatcher m;
  std::vector<std::uint64_t> answered;
  for (const Arrival& a : arrivals) {
    MatchedControlInput out;
    const double tag = static_cast<double>(a.stamp) * 1e-6;
    const ControlInputStatus s = a.is_state ? m.addState(a.stamp, stateAt(tag), &out)
                                            : m.addGyro(a.stamp, Eigen::Vector3d(tag, 0, 0), &out);
    if (s == ControlInputStatus::kReady) {
      answered.push_back(out.stamp_ns);
      EXPECT_EQ(out.state.position_m.x(), static_cast<double>(out.stamp_ns) * 1e-6);
      EXPECT_EQ(out.state.angular_velocity_radps.x(), static_cast<double>(out.stamp_ns) * 1e-6);
    }
  }
  ASSERT_EQ(answered.size(), 50u);
  for (std::size_t k = 0; k < answered.size(); ++k) EXPECT_EQ(answered[k], (k + 1) * 2000000);
}

TEST(ControlInputMatcher, RepeatsAndStaleDataAreRecognised) {
  ControlInputMatcher m;
  MatchedControlInput out;
  m.addState(2000000, stateAt(1.0), &out);
  m.addGyro(4000000, Eigen::Vector3d::Zero(), &out);  // a half of a later tick
  m.addState(4000000, stateAt(2.0), &out);            // completes 4 ms; the lone 2 ms half is dropped
  EXPECT_EQ(m.lastAnsweredStamp_ns(), 4000000u);
  EXPECT_EQ(m.buffered(), 0u);
  EXPECT_EQ(m.addGyro(4000000, Eigen::Vector3d::Zero(), &out), ControlInputStatus::kRepeat);
  EXPECT_EQ(m.addState(4000000, stateAt(2.0), &out), ControlInputStatus::kRepeat);
  EXPECT_EQ(m.addGyro(2000000, Eigen::Vector3d::Zero(), &out), ControlInputStatus::kStale);
  EXPECT_EQ(m.buffered(), 0u);
}

}  // namespace
}  // namespace agri_fly
