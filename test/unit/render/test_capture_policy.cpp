#include <gtest/gtest.h>

#include <cmath>

#include "agri_fly/render/capture_policy.h"
#include "agri_fly/render/frame_schedule.h"

using namespace agri_fly;

namespace {

constexpr std::uint64_t kMs = 1000000;  // ns
constexpr std::int64_t kTickNs = 2 * kMs;  // the 2 ms control tick

enum Camera : std::size_t { kFront, kChase, kLeft };  // navigation, on demand, dataset

std::vector<CaptureCamera> cameras() { return {{"front", false, false}, {"chase", false, true}, {"left", true, false}}; }

CapturePolicyParams fromMission() {
  CapturePolicyParams p;
  p.dataset = true;
  p.capture_from_mission = true;
  return p;
}

// The mission's 10 Hz decisions: it captures with `left` at the ticks 0.3, 0.4 and 0.5 s.
void feedMission(CapturePolicy& policy, int up_to_decisecond) {
  for (int k = 0; k <= up_to_decisecond; ++k)
    policy.addMissionStatus(k * 100 * kMs, k >= 3 && k <= 5, {"left"}, false);
}

struct Rendered {
  std::vector<std::uint64_t> front, chase, left, captured;  // frame stamps [ns]
};

// A second of flight: every camera at 30 Hz on the 2 ms grid, frames as quadcopter_sim's odometry
// makes them due (framesDue), each decided by the policy.
Rendered fly(CapturePolicy& policy, bool chase_watched) {
  const TickClock clock(0.002);
  Rendered r;
  for (std::int64_t tick = 1; tick <= 500; ++tick) {
    for (const DueFrame& due : framesDue(clock, {30.0, 30.0, 30.0}, tick - 1, tick)) {
      const std::uint64_t ns = static_cast<std::uint64_t>(due.tick * kTickNs);
      for (std::size_t cam : due.cameras) {
        EXPECT_TRUE(policy.decisionSettled(ns)) << ns;
        const bool captured = policy.mayCapture(cam) && policy.captures(cam, ns);
        if (!policy.renders(cam, captured, cam == kChase && chase_watched)) continue;
        (cam == kFront ? r.front : cam == kChase ? r.chase : r.left).push_back(ns);
        if (captured) r.captured.push_back(ns);
      }
    }
  }
  return r;
}

// The 30 Hz frame stamps in (0, 1] s, in closed form: round(n / 30 / 0.002) ticks.
std::vector<std::uint64_t> frameStamps() {
  std::vector<std::uint64_t> out;
  for (int n = 1; n <= 30; ++n) out.push_back(static_cast<std::uint64_t>(std::llround(n / 30.0 / 0.002)) * kTickNs);
  return out;
}

}  // namespace

TEST(CapturePolicy, NavigationCameraEveryFrameTickOthersOnlyWhenNeeded) {
  CapturePolicy policy(cameras(), fromMission());
  feedMission(policy, 10);
  const Rendered r = fly(policy, false);
  EXPECT_EQ(r.front, frameStamps());  // the lockstep contract: every frame tick
  EXPECT_TRUE(r.chase.empty());       // no subscriber, no capture: nothing rendered
  // Dataset frames only while capturing: a frame at f follows the decision of the last tick at or
  // before f - 0.1 s, and the ticks 0.3 to 0.5 s capture, so the frames in [0.4, 0.7) s.
  std::vector<std::uint64_t> expected;
  for (std::uint64_t ns : frameStamps())
    if (ns >= 400 * kMs && ns < 700 * kMs) expected.push_back(ns);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(r.captured, expected);
  EXPECT_EQ(r.left, expected);  // between captures nobody watches it: not rendered
}

TEST(CapturePolicy, WatchedOnDemandCameraRendersEveryFrame) {
  CapturePolicy policy(cameras(), fromMission());
  feedMission(policy, 10);
  EXPECT_EQ(fly(policy, true).chase, frameStamps());
}

TEST(CapturePolicy, WithoutTheMissionEveryDatasetFrameIsCaptured) {
  CapturePolicyParams p;
  p.dataset = true;
  CapturePolicy policy(cameras(), p);  // no mission status at all
  const Rendered r = fly(policy, false);
  EXPECT_EQ(r.left, frameStamps());
  EXPECT_EQ(r.captured, frameStamps());
}

TEST(CapturePolicy, NoDatasetNoCaptureAndTheDatasetCameraIsAnOrdinaryOne) {
  CapturePolicyParams p;
  p.capture_from_mission = true;
  CapturePolicy policy(cameras(), p);
  feedMission(policy, 10);
  const Rendered r = fly(policy, false);
  EXPECT_TRUE(r.captured.empty());
  EXPECT_EQ(r.left, frameStamps());
}

TEST(CapturePolicy, AClosedDatasetTakesNoMoreFrames) {
  CapturePolicy policy(cameras(), fromMission());
  feedMission(policy, 10);
  policy.closeDataset();
  EXPECT_FALSE(policy.mayCapture(kLeft));
  const Rendered r = fly(policy, false);
  EXPECT_TRUE(r.captured.empty());
  EXPECT_TRUE(r.left.empty());
}

TEST(CapturePolicy, DecisionSettledOnceANewerStatusCame) {
  CapturePolicy policy(cameras(), fromMission());
  EXPECT_FALSE(policy.decisionSettled(450 * kMs));
  feedMission(policy, 3);  // up to the tick at 0.3 s
  // A frame at 0.45 s follows the tick at 0.3 s (the last at or before 0.35 s), and the tick at
  // 0.4 s could not change that.
  EXPECT_TRUE(policy.decisionSettled(450 * kMs));
  EXPECT_TRUE(policy.captures(kLeft, 450 * kMs));
  // A frame at 0.5 s may follow the tick at 0.4 s, not in yet.
  EXPECT_FALSE(policy.decisionSettled(500 * kMs));
  policy.addMissionStatus(400 * kMs, false, {}, false);
  EXPECT_TRUE(policy.decisionSettled(500 * kMs));
  EXPECT_FALSE(policy.captures(kLeft, 500 * kMs));
  // The end of the mission settles everything: no decision follows.
  policy.addMissionStatus(500 * kMs, false, {}, true);
  EXPECT_TRUE(policy.missionOver());
  EXPECT_TRUE(policy.decisionSettled(2000 * kMs));
}

TEST(CapturePolicy, OnlyTheNamedCamerasCapture) {
  std::vector<CaptureCamera> cams = cameras();
  cams.push_back({"right", true, false});
  CapturePolicy policy(cams, fromMission());
  policy.addMissionStatus(0, true, {"left"}, false);
  policy.addMissionStatus(100 * kMs, true, {"left"}, false);
  EXPECT_TRUE(policy.captures(kLeft, 150 * kMs));
  EXPECT_FALSE(policy.captures(3, 150 * kMs));
  EXPECT_FALSE(policy.captures(kFront, 150 * kMs));  // not a dataset camera
}
