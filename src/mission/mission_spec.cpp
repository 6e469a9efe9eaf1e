#include "agri_fly/mission/mission_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/strict_input.h"

namespace agri_fly {

std::string MissionSpec::validate() const {
  const MissionLimits& L = kMissionLimits;
  auto range = [](double lo, double hi, const char* unit) {
    std::ostringstream r;
    r << "must be in (" << lo << ", " << hi << "] " << unit;
    return r.str();
  };
  if (name.size() > L.max_name_chars) return "name: longer than " + std::to_string(L.max_name_chars) + " characters";
  if (scene.size() > L.max_name_chars) return "scene: longer than " + std::to_string(L.max_name_chars) + " characters";
  if (!(takeoff_altitude_m > 0.0) || !(takeoff_altitude_m <= L.max_altitude_m))
    return "takeoff_altitude_m: " + range(0, L.max_altitude_m, "m");
  if (!(acceptance_radius_m > 0.0) || !(acceptance_radius_m <= L.max_acceptance_radius_m))
    return "acceptance_radius_m: " + range(0, L.max_acceptance_radius_m, "m");
  if (!(max_speed_mps > 0.0) || max_speed_mps > L.max_speed_mps) return "max_speed_mps: must be in (0, 10]";
  if (!(time_limit_s > 0.0) || !(time_limit_s <= L.max_time_limit_s))
    return "time_limit_s: " + range(0, L.max_time_limit_s, "s");
  if (!(landing_speed_mps >= L.min_landing_speed_mps) || !(landing_speed_mps <= L.max_landing_speed_mps)) {
    std::ostringstream r;
    r << "landing_speed_mps: must be in [" << L.min_landing_speed_mps << ", " << L.max_landing_speed_mps << "] m/s";
    return r.str();
  }
  if (record_cameras.size() > L.max_record_cameras)
    return "record_cameras: at most " + std::to_string(L.max_record_cameras) + " cameras";
  if (waypoints.empty()) return "waypoints: at least one is needed";
  if (waypoints.size() > L.max_waypoints) return "waypoints: at most " + std::to_string(L.max_waypoints) + " waypoints";
  if (start && !start->position_m.allFinite()) return "start.position: must be finite";
  if (start && !std::isfinite(start->yaw_rad)) return "start.yaw_deg: must be finite";
  double path_m = takeoff_altitude_m, holds_s = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const auto& w = waypoints[i];
    const std::string key = "waypoints[" + std::to_string(i) + "]";
    if (!w.position_m.allFinite()) return key + ".position: must be finite";
    if (w.position_m.z() < 0.3) return key + ".position: z must be at least 0.3 m above the ground";
    if (w.position_m.z() > L.max_altitude_m) {
      std::ostringstream r;
      r << key << ".position: z " << w.position_m.z() << " m is above the " << L.max_altitude_m << " m ceiling";
      return r.str();
    }
    if (w.yaw_rad && !std::isfinite(*w.yaw_rad)) return key + ".yaw: must be finite";
    if (!(w.speed_mps >= 0.0) || w.speed_mps > L.max_speed_mps) return key + ".speed: must be in [0, 10]";
    if (!(w.hold_s >= 0.0) || !(w.hold_s <= L.max_hold_s)) return key + ".hold_s: must be in [0, 3600] s";
    holds_s += w.hold_s;
    if (i == 0) continue;
    const double spacing = (w.position_m - waypoints[i - 1].position_m).norm();
    path_m += spacing;
    // A waypoint within the acceptance radius of the one before is reached as soon as that one is.
    if (spacing > 0.0 && spacing <= acceptance_radius_m) {
      std::ostringstream r;
      r << key << ".position: " << spacing << " m from waypoints[" << i - 1 << "], within acceptance_radius_m "
        << acceptance_radius_m << " m: it would count as reached at once";
      return r.str();
    }
  }
  // No flight is shorter than its path at the speed limit (plus its holds).
  const double shortest_s = path_m / max_speed_mps + holds_s;
  if (time_limit_s < shortest_s) {
    std::ostringstream r;
    r.precision(3);
    r << "time_limit_s: " << time_limit_s << " s is shorter than the " << path_m << " m path (take-off and waypoints) takes at max_speed_mps "
      << max_speed_mps << " with its holds (" << shortest_s << " s)";
    return r.str();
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
  const nlohmann::json root = parseJsonStrict(text, origin);
  if (!root.is_object()) throw ConfigError(origin, "", "top level must be an object");
  MissionSpec m;
  static const std::vector<std::string> known = {"name",          "scene",        "takeoff_altitude_m",
                                                 "acceptance_radius_m", "max_speed_mps", "time_limit_s",
                                                 "landing_speed_mps", "record_cameras", "waypoints", "start"};
  for (const auto& item : root.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end())
      throw ConfigError(origin, item.key(), unknownKeyReason(item.key(), known));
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
  const std::string ext = lowerCaseExtension(path);
  if (ext != ".json" && ext != ".csv")
    throw ConfigError(path, "", "unknown extension '" + ext + "': a mission file is .json or .csv");
  const std::string text = readRegularFile(path, kMissionLimits.max_file_bytes);
  MissionSpec m = ext == ".csv" ? parseMissionCsv(text, path) : parseMissionJson(text, path);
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
