#include "agri_fly/mission/mission_spec.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agri_fly/common/config_error.h"

namespace agri_fly {

std::string MissionSpec::validate() const {
  if (!(takeoff_altitude_m > 0.0) || !std::isfinite(takeoff_altitude_m)) return "takeoff_altitude_m: must be positive";
  if (!(acceptance_radius_m > 0.0)) return "acceptance_radius_m: must be positive";
  if (!(max_speed_mps > 0.0) || max_speed_mps > 10.0) return "max_speed_mps: must be in (0, 10]";
  if (!(time_limit_s > 0.0)) return "time_limit_s: must be positive";
  if (!(landing_speed_mps > 0.0)) return "landing_speed_mps: must be positive";
  if (waypoints.empty()) return "waypoints: at least one is needed";
  if (start && !start->position_m.allFinite()) return "start.position: must be finite";
  if (start && !std::isfinite(start->yaw_rad)) return "start.yaw_deg: must be finite";
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const auto& w = waypoints[i];
    const std::string key = "waypoints[" + std::to_string(i) + "]";
    if (!w.position_m.allFinite()) return key + ".position: must be finite";
    if (w.position_m.z() < 0.3) return key + ".position: z must be at least 0.3 m above the ground";
    if (w.yaw_rad && !std::isfinite(*w.yaw_rad)) return key + ".yaw: must be finite";
    if (!(w.speed_mps >= 0.0) || w.speed_mps > 10.0) return key + ".speed: must be in [0, 10]";
    if (!(w.hold_s >= 0.0)) return key + ".hold_s: must be >= 0";
  }
  return "";
}

namespace {

double number(const nlohmann::json& j, const std::string& key, const std::string& origin, const std::string& path) {
  if (!j.is_number()) throw ConfigError(origin, path, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw ConfigError(origin, path, "must be finite");
  (void)key;
  return v;
}

double optionalNumber(const nlohmann::json& obj, const std::string& key, double fallback, const std::string& origin,
                      const std::string& prefix) {
  const auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  return number(*it, key, origin, prefix.empty() ? key : prefix + "." + key);
}

}  // namespace

MissionSpec parseMissionJson(const std::string& text, const std::string& origin) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(origin, "", std::string("malformed JSON: ") + e.what());
  }
  if (!root.is_object()) throw ConfigError(origin, "", "top level must be an object");
  MissionSpec m;
  static const char* known[] = {"name", "scene", "takeoff_altitude_m", "acceptance_radius_m", "max_speed_mps",
                                "time_limit_s", "landing_speed_mps", "record_cameras", "waypoints", "start"};
  for (const auto& item : root.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || item.key() == k;
    if (!ok) throw ConfigError(origin, item.key(), "unknown key");
  }
  if (root.contains("name")) m.name = root["name"].is_string() ? root["name"].get<std::string>() : throw ConfigError(origin, "name", "expected a string");
  if (root.contains("scene")) m.scene = root["scene"].is_string() ? root["scene"].get<std::string>() : throw ConfigError(origin, "scene", "expected a string");
  m.takeoff_altitude_m = optionalNumber(root, "takeoff_altitude_m", m.takeoff_altitude_m, origin, "");
  m.acceptance_radius_m = optionalNumber(root, "acceptance_radius_m", m.acceptance_radius_m, origin, "");
  m.max_speed_mps = optionalNumber(root, "max_speed_mps", m.max_speed_mps, origin, "");
  m.time_limit_s = optionalNumber(root, "time_limit_s", m.time_limit_s, origin, "");
  m.landing_speed_mps = optionalNumber(root, "landing_speed_mps", m.landing_speed_mps, origin, "");
  if (root.contains("record_cameras")) {
    const auto& cams = root["record_cameras"];
    if (!cams.is_array()) throw ConfigError(origin, "record_cameras", "expected a list of camera names");
    for (std::size_t i = 0; i < cams.size(); ++i) {
      if (!cams[i].is_string()) throw ConfigError(origin, "record_cameras[" + std::to_string(i) + "]", "expected a string");
      m.record_cameras.push_back(cams[i].get<std::string>());
    }
  }
  if (root.contains("start")) {
    const auto& st = root["start"];
    if (!st.is_object()) throw ConfigError(origin, "start", "expected {\"position\": [x, y, z], \"yaw_deg\": deg}");
    for (const auto& item : st.items())
      if (item.key() != "position" && item.key() != "yaw_deg")
        throw ConfigError(origin, "start." + item.key(), "unknown key (position, yaw_deg)");
    if (!st.contains("position")) throw ConfigError(origin, "start.position", "missing");
    const auto& p = st["position"];
    if (!p.is_array() || p.size() != 3) throw ConfigError(origin, "start.position", "expected [x, y, z]");
    MissionStart start;
    for (int a = 0; a < 3; ++a) start.position_m[a] = number(p[a], "", origin, "start.position[" + std::to_string(a) + "]");
    start.yaw_rad = optionalNumber(st, "yaw_deg", 0.0, origin, "start") * M_PI / 180.0;
    m.start = start;
  }
  if (!root.contains("waypoints")) throw ConfigError(origin, "waypoints", "missing");
  const auto& wps = root["waypoints"];
  if (!wps.is_array()) throw ConfigError(origin, "waypoints", "expected a list");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string key = "waypoints[" + std::to_string(i) + "]";
    const auto& w = wps[i];
    MissionWaypoint wp;
    if (w.is_array()) {  // shorthand [x, y, z]
      if (w.size() != 3) throw ConfigError(origin, key, "expected [x, y, z]");
      for (int a = 0; a < 3; ++a) wp.position_m[a] = number(w[a], "", origin, key + "[" + std::to_string(a) + "]");
    } else if (w.is_object()) {
      if (!w.contains("position")) throw ConfigError(origin, key + ".position", "missing");
      const auto& p = w["position"];
      if (!p.is_array() || p.size() != 3) throw ConfigError(origin, key + ".position", "expected [x, y, z]");
      for (int a = 0; a < 3; ++a)
        wp.position_m[a] = number(p[a], "", origin, key + ".position[" + std::to_string(a) + "]");
      if (w.contains("yaw")) wp.yaw_rad = number(w["yaw"], "yaw", origin, key + ".yaw");
      wp.speed_mps = optionalNumber(w, "speed", 0.0, origin, key);
      wp.hold_s = optionalNumber(w, "hold_s", 0.0, origin, key);
      if (w.contains("capture")) {
        if (!w["capture"].is_boolean()) throw ConfigError(origin, key + ".capture", "expected true or false");
        wp.capture = w["capture"].get<bool>();
      }
      for (const auto& item : w.items()) {
        const std::string& k = item.key();
        if (k != "position" && k != "yaw" && k != "speed" && k != "hold_s" && k != "capture")
          throw ConfigError(origin, key + "." + k, "unknown key (position, yaw, speed, hold_s, capture)");
      }
    } else {
      throw ConfigError(origin, key, "expected an object or [x, y, z]");
    }
    m.waypoints.push_back(wp);
  }
  const std::string reason = m.validate();
  if (!reason.empty()) {
    const auto colon = reason.find(": ");
    throw ConfigError(origin, reason.substr(0, colon), reason.substr(colon + 2));
  }
  return m;
}

MissionSpec parseMissionCsv(const std::string& text, const std::string& origin) {
  MissionSpec m;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    double x, y, z;
    char tail = 0;
    if (std::sscanf(line.c_str(), " %lf , %lf , %lf %c", &x, &y, &z, &tail) != 3 || !std::isfinite(x) ||
        !std::isfinite(y) || !std::isfinite(z))
      throw ConfigError(origin, "line " + std::to_string(number), "expected x,y,z");
    MissionWaypoint wp;
    wp.position_m = Eigen::Vector3d(x, y, z);
    m.waypoints.push_back(wp);
  }
  const std::string reason = m.validate();
  if (!reason.empty()) {
    const auto colon = reason.find(": ");
    throw ConfigError(origin, reason.substr(0, colon), reason.substr(colon + 2));
  }
  return m;
}

MissionSpec loadMissionFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const bool csv = path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
  MissionSpec m = csv ? parseMissionCsv(buffer.str(), path) : parseMissionJson(buffer.str(), path);
  if (m.name.empty()) {
    const auto slash = path.find_last_of('/');
    const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
    m.name = file.substr(0, file.find_last_of('.'));
  }
  return m;
}

MissionStart resolveStartPose(const MissionSpec* mission, const std::optional<Eigen::Vector3d>& position,
                              const std::optional<double>& yaw, const MissionStart& fallback) {
  MissionStart out = fallback;
  if (mission && mission->start) {
    out = *mission->start;
  } else if (mission && !mission->waypoints.empty()) {
    // No start given: on the ground under the first waypoint, facing the second (a grower's
    // mission lists where to fly; the ground under its first point is in the open).
    const std::vector<MissionWaypoint>& w = mission->waypoints;
    out.position_m = Eigen::Vector3d(w[0].position_m.x(), w[0].position_m.y(), 0.0);
    out.yaw_rad = 0.0;
    if (w.size() > 1) {
      const Eigen::Vector2d d = (w[1].position_m - w[0].position_m).head<2>();
      if (d.norm() > 1e-6) out.yaw_rad = std::atan2(d.y(), d.x());
    }
  }
  if (position) out.position_m = *position;
  if (yaw) out.yaw_rad = *yaw;
  return out;
}

}  // namespace agri_fly
