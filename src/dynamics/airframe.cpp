#include "agri_fly/dynamics/airframe.h"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "agri_fly/common/config_error.h"
#include "agri_fly/common/physical_constants.h"

namespace agri_fly {

std::string AirframeParams::validate() const {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) return "mass must be positive";
  if (!inertia_kgm2.allFinite()) return "inertia must be finite";
  if ((inertia_kgm2 - inertia_kgm2.transpose()).norm() > 1e-12) return "inertia must be symmetric";
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia_kgm2);
  if (eig.eigenvalues().minCoeff() <= 0.0) return "inertia must be positive definite";
  if (rotors.size() < 4) return "needs at least 4 rotors, found " + std::to_string(rotors.size());
  for (const auto& r : rotors) {
    const std::string where = "rotor " + r.name + ": ";
    if (!r.position_m.allFinite()) return where + "position must be finite";
    if (r.spin_direction != 1 && r.spin_direction != -1) return where + "spin direction must be +1 or -1";
    if (!(r.thrust_coefficient > 0.0)) return where + "thrust_coefficient must be positive";
    if (!(r.torque_coefficient >= 0.0)) return where + "torque_coefficient must be >= 0";
    if (!(r.min_speed_radps >= 0.0) || !(r.max_speed_radps > r.min_speed_radps))
      return where + "needs 0 <= min_speed < max_speed";
    if (!(r.time_constant_up_s >= 0.0) || !(r.time_constant_down_s >= 0.0))
      return where + "time constants must be >= 0";
    if (!(r.rotor_inertia_kgm2 >= 0.0)) return where + "rotor_inertia must be >= 0";
  }
  if (!(linear_drag_N_per_mps >= 0.0) || !(angular_drag_Nm_per_radps >= 0.0)) return "drag must be >= 0";
  if (!(collision_radius_m > 0.0)) return "collision_radius must be positive";
  if (!(landing_gear_height_m >= 0.0)) return "landing_gear_height must be >= 0";
  if (totalMaxThrust_N() <= mass_kg * kGravity) return "rotors cannot lift the vehicle (max thrust <= weight)";
  return "";
}

double AirframeParams::totalMaxThrust_N() const {
  double total = 0.0;
  for (const auto& r : rotors) total += r.maxThrust_N();
  return total;
}

double AirframeParams::hoverRotorSpeed_radps(double gravity_mps2) const {
  double kf_sum = 0.0;
  for (const auto& r : rotors) kf_sum += r.thrust_coefficient;
  return std::sqrt(mass_kg * gravity_mps2 / kf_sum);
}

namespace {

double requiredAttribute(const tinyxml2::XMLElement* e, const char* name, const std::string& origin,
                         const std::string& element) {
  double value = 0.0;
  const tinyxml2::XMLError err = e->QueryDoubleAttribute(name, &value);
  if (err == tinyxml2::XML_NO_ATTRIBUTE) throw ConfigError(origin, element + "@" + name, "missing");
  if (err != tinyxml2::XML_SUCCESS || !std::isfinite(value))
    throw ConfigError(origin, element + "@" + name, "expected a number");
  return value;
}

double optionalAttribute(const tinyxml2::XMLElement* e, const char* name, double fallback, const std::string& origin,
                         const std::string& element) {
  return e->Attribute(name) ? requiredAttribute(e, name, origin, element) : fallback;
}

}  // namespace

AirframeParams parseAirframeUrdf(const std::string& xml, const std::string& origin) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw ConfigError(origin, "", "not a valid URDF (urdfdom could not parse it)");
  AirframeParams a;
  a.name = model->getName();

  const urdf::LinkConstSharedPtr base = model->getLink("base_link");
  if (!base) throw ConfigError(origin, "link[base_link]", "missing");
  if (!base->inertial) throw ConfigError(origin, "link[base_link]/inertial", "missing");
  a.mass_kg = base->inertial->mass;
  const auto& in = *base->inertial;
  a.inertia_kgm2 << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!(a.mass_kg > 0.0)) throw ConfigError(origin, "link[base_link]/inertial/mass", "must be positive");

  // Rotors: continuous joints named rotor_<i>_joint, ordered by i.
  std::map<int, RotorParams> rotors;
  for (const auto& kv : model->joints_) {
    const std::string& name = kv.first;
    if (name.rfind("rotor_", 0) != 0) continue;
    const urdf::JointSharedPtr& j = kv.second;
    const std::string key = "joint[" + name + "]";
    if (j->type != urdf::Joint::CONTINUOUS) throw ConfigError(origin, key, "rotor joints must be continuous");
    if (j->parent_link_name != "base_link") throw ConfigError(origin, key, "rotor joints must attach to base_link");
    int index = -1;
    if (std::sscanf(name.c_str(), "rotor_%d_joint", &index) != 1 || index < 0)
      throw ConfigError(origin, key, "rotor joints are named rotor_<index>_joint");
    RotorParams r;
    r.name = name;
    const auto& p = j->parent_to_joint_origin_transform.position;
    r.position_m = Eigen::Vector3d(p.x, p.y, p.z);
    if (std::abs(j->axis.x) > 1e-9 || std::abs(j->axis.y) > 1e-9 || std::abs(std::abs(j->axis.z) - 1.0) > 1e-9)
      throw ConfigError(origin, key + "/axis", "rotor axis must be 0 0 1 (CCW) or 0 0 -1 (CW)");
    r.spin_direction = j->axis.z > 0 ? 1 : -1;
    if (!j->limits) throw ConfigError(origin, key + "/limit", "missing (velocity is the max rotor speed)");
    r.max_speed_radps = j->limits->velocity;
    rotors[index] = r;
  }

  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS) throw ConfigError(origin, "", "malformed XML");
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  const tinyxml2::XMLElement* frame = robot->FirstChildElement("agri_fly_airframe");
  if (!frame) throw ConfigError(origin, "agri_fly_airframe", "missing");
  a.linear_drag_N_per_mps = requiredAttribute(frame, "linear_drag", origin, "agri_fly_airframe");
  a.angular_drag_Nm_per_radps = optionalAttribute(frame, "angular_drag", 0.0, origin, "agri_fly_airframe");
  a.collision_radius_m = requiredAttribute(frame, "collision_radius", origin, "agri_fly_airframe");
  a.landing_gear_height_m = optionalAttribute(frame, "landing_gear_height", 0.0, origin, "agri_fly_airframe");

  std::map<std::string, bool> configured;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("agri_fly_rotor"); e;
       e = e->NextSiblingElement("agri_fly_rotor")) {
    const char* joint = e->Attribute("joint");
    if (!joint) throw ConfigError(origin, "agri_fly_rotor@joint", "missing");
    const std::string key = std::string("agri_fly_rotor[") + joint + "]";
    RotorParams* r = nullptr;
    for (auto& kv : rotors)
      if (kv.second.name == joint) r = &kv.second;
    if (!r) throw ConfigError(origin, key, "names no rotor_<i>_joint of this URDF");
    r->thrust_coefficient = requiredAttribute(e, "thrust_coefficient", origin, key);
    r->torque_coefficient = requiredAttribute(e, "torque_coefficient", origin, key);
    r->min_speed_radps = optionalAttribute(e, "min_speed", 0.0, origin, key);
    r->time_constant_up_s = requiredAttribute(e, "time_constant_up", origin, key);
    r->time_constant_down_s = optionalAttribute(e, "time_constant_down", r->time_constant_up_s, origin, key);
    r->rotor_inertia_kgm2 = optionalAttribute(e, "rotor_inertia", 0.0, origin, key);
    if (r->time_constant_up_s < 0.0) throw ConfigError(origin, key + "@time_constant_up", "must be >= 0");
    if (r->time_constant_down_s < 0.0) throw ConfigError(origin, key + "@time_constant_down", "must be >= 0");
    configured[joint] = true;
  }
  for (const auto& kv : rotors) {
    if (!configured.count(kv.second.name))
      throw ConfigError(origin, "agri_fly_rotor[" + kv.second.name + "]", "missing for this rotor joint");
    a.rotors.push_back(kv.second);
  }
  int expected = 0;
  for (const auto& kv : rotors)
    if (kv.first != expected++) throw ConfigError(origin, "joint[rotor_" + std::to_string(expected - 1) + "_joint]", "missing (rotor indices must be 0..N-1)");

  const std::string reason = a.validate();
  if (!reason.empty()) throw ConfigError(origin, "", reason);
  return a;
}

AirframeParams loadAirframeUrdf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseAirframeUrdf(buffer.str(), path);
}

}  // namespace agri_fly
