#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "agri_fly/mission/mission_report.h"

using namespace agri_fly;

namespace {

MissionSpec spec() {
  MissionSpec m;
  m.name = "two rows";
  m.max_speed_mps = 1.25;
  m.waypoints = {{Eigen::Vector3d(5, 0, 2), {}, 0, 0, false}, {Eigen::Vector3d(5, 6, 2), {}, 0, 1.0, true},
                 {Eigen::Vector3d(0, 6, 2), {}, 0, 0, false}};
  return m;
}

MissionOutcome landed() {
  MissionOutcome o;
  o.succeeded = true;
  o.end_code = MissionEndCode::kCompleted;
  o.start_s = 6.5;
  o.waypoints_reached = 3;
  o.route_goals_passed = 4;
  return o;
}

MissionRunRecord run() {
  MissionRunRecord r;
  r.end_s = 80.5;
  r.first_stamp_s = 0.5;
  r.wall_s = 40.0;
  r.collisions = 0;
  r.planner_fallback_frames = 17;
  r.planner_behaviour_frames = {{"brake", 5}, {"scan", 12}};
  r.path_length_m = 71.25;
  r.min_clearance_m = 0.75;
  r.min_clearance_time_s = 33.25;
  r.min_clearance_part_id = 412;
  r.fruits_imaged = 96;
  return r;
}

nlohmann::json roundTrip(const MissionOutcome& o, const MissionRunRecord& r) {
  const std::string text = missionReportJson(composeMissionReport(spec(), o, r));
  EXPECT_EQ(text.back(), '\n');
  return nlohmann::json::parse(text);
}

}  // namespace

TEST(MissionReport, RoundTripKeepsEveryField) {
  const nlohmann::json j = roundTrip(landed(), run());
  EXPECT_EQ(j.size(), 22u);  // every field below, no more
  EXPECT_EQ(j.at("mission"), "two rows");
  EXPECT_DOUBLE_EQ(j.at("max_speed_mps").get<double>(), 1.25);
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("reason"), "landed");
  EXPECT_EQ(j.at("end_reason"), "completed");
  EXPECT_EQ(j.at("failed_nodes"), nlohmann::json::object());
  EXPECT_EQ(j.at("planner_fallback_frames"), 17);
  EXPECT_EQ(j.at("route_goals_passed"), 4);
  EXPECT_EQ(j.at("route_problem"), "");
  EXPECT_EQ(j.at("planner_behaviour_frames"), (nlohmann::json{{"brake", 5}, {"scan", 12}}));
  EXPECT_EQ(j.at("collisions"), 0);
  EXPECT_EQ(j.at("waypoints_reached"), 3);
  EXPECT_EQ(j.at("waypoints_total"), 3);
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 80.5 - 6.5);  // take-off to the end
  EXPECT_DOUBLE_EQ(j.at("path_length_m").get<double>(), 71.25);
  EXPECT_DOUBLE_EQ(j.at("min_clearance_m").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(j.at("min_clearance_time_s").get<double>(), 33.25);
  EXPECT_EQ(j.at("min_clearance_part_id"), 412);
  EXPECT_EQ(j.at("fruits_imaged"), 96);
  EXPECT_DOUBLE_EQ(j.at("simulated_s").get<double>(), 80.0);  // first estimate to the end
  EXPECT_DOUBLE_EQ(j.at("wall_s").get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(j.at("real_time_factor").get<double>(), 2.0);
}

TEST(MissionReport, EndReasonCodes) {
  const std::pair<MissionEndCode, const char*> codes[] = {
      {MissionEndCode::kCollision, "collision"},       {MissionEndCode::kEstimatorDiverged, "estimator_diverged"},
      {MissionEndCode::kTimeLimit, "time_limit"},      {MissionEndCode::kPlannerExhausted, "planner_exhausted"},
      {MissionEndCode::kPlannerFailure, "planner_failure"}, {MissionEndCode::kLandingTimeout, "landing_timeout"}};
  for (const auto& [code, name] : codes) {
    MissionOutcome o = landed();
    o.succeeded = false;
    o.end_code = code;
    o.abort_reason = std::string("because of ") + name;
    const nlohmann::json j = roundTrip(o, run());
    EXPECT_FALSE(j.at("success").get<bool>()) << name;
    EXPECT_EQ(j.at("end_reason"), name);
    EXPECT_EQ(j.at("reason"), std::string("because of ") + name);
  }
}

TEST(MissionReport, AnInterruptedRunIsNoSuccessWhateverTheStateMachineSays) {
  MissionRunRecord r = run();
  r.interrupted = "interrupted at 12 s (flying): the launch was shut down";
  const nlohmann::json j = roundTrip(landed(), r);
  EXPECT_FALSE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("end_reason"), "interrupted");
  EXPECT_EQ(j.at("reason"), r.interrupted);
}

// A flight that landed while its ground truth (scene_manager) was gone is no success, and a run
// stopped because a node died names that node before the shutdown that followed.
TEST(MissionReport, AFailedNodeFailsTheRunAndIsNamedFirst) {
  MissionRunRecord r = run();
  r.failed_nodes = {{"scene_manager", "died"}};
  nlohmann::json j = roundTrip(landed(), r);
  EXPECT_FALSE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("end_reason"), "node_failed");
  EXPECT_EQ(j.at("reason"), "scene_manager died; the flight landed, but the run is incomplete");
  EXPECT_EQ(j.at("failed_nodes"), (nlohmann::json{{"scene_manager", "died"}}));

  r.failed_nodes = {{"state_estimator", "died"}, {"depth_planner", "not running"}};
  r.interrupted = "interrupted at 12 s (flying): the launch was shut down";
  j = roundTrip(landed(), r);
  EXPECT_EQ(j.at("end_reason"), "node_failed");
  EXPECT_EQ(j.at("reason"), "depth_planner not running, state_estimator died; " + r.interrupted);
}

TEST(MissionReport, NothingMeasuredIsNullOrZero) {
  MissionOutcome o;  // never took off
  MissionRunRecord r;
  r.end_s = 3.0;
  const nlohmann::json j = roundTrip(o, r);
  EXPECT_TRUE(j.at("min_clearance_m").is_null());
  EXPECT_TRUE(j.at("min_clearance_time_s").is_null());
  EXPECT_DOUBLE_EQ(j.at("duration_s").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("simulated_s").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("real_time_factor").get<double>(), 0.0);
  EXPECT_EQ(j.at("end_reason"), "none");
  EXPECT_EQ(j.at("planner_behaviour_frames"), nlohmann::json::object());
}

TEST(MissionReport, OutcomeOfAFreshStateMachine) {
  MissionManager manager(spec(), MissionManagerParams());
  const MissionOutcome o = missionOutcome(manager);
  EXPECT_FALSE(o.succeeded);
  EXPECT_EQ(o.end_code, MissionEndCode::kNone);
  EXPECT_LT(o.start_s, 0.0);
  EXPECT_EQ(o.waypoints_reached, 0);
}

TEST(MissionReport, MarkdownHeadlines) {
  MissionOutcome o = landed();
  o.succeeded = false;
  o.end_code = MissionEndCode::kTimeLimit;
  o.abort_reason = "time limit of 60 s reached";
  const std::string md = missionReportMarkdown(composeMissionReport(spec(), o, run()));
  EXPECT_EQ(md.rfind("# Mission report: two rows\n", 0), 0u);
  EXPECT_NE(md.find("| result | FAILED: time limit of 60 s reached |"), std::string::npos) << md;
  EXPECT_NE(md.find("| waypoints | 3 of 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| duration | 74 s |"), std::string::npos) << md;
  EXPECT_NE(md.find("| min clearance | 0.75 m at 33.25 s (part 412) |"), std::string::npos) << md;
  MissionRunRecord none = run();
  none.min_clearance_m = std::numeric_limits<double>::infinity();
  EXPECT_NE(missionReportMarkdown(composeMissionReport(spec(), landed(), none)).find("| min clearance | n/a |"),
            std::string::npos);
}
