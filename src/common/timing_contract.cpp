#include "agri_fly/common/timing_contract.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/config_schema.h"
#include "agri_fly/common/package_paths.h"
#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

namespace {
std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::string TimingContract::validate() const {
  if (!(tick_s > 0.0)) return "tick_s: must be > 0";
  if (!(depth_rate_hz > 0.0 && depth_rate_hz <= 1.0 / tick_s)) return "depth_rate_hz: must be in (0, 1 / tick_s]";
  if (depth_camera.empty()) return "depth_camera: must not be empty";
  if (!(mission_rate_hz > 0.0 && mission_rate_hz <= 1.0 / tick_s)) return "mission_rate_hz: must be in (0, 1 / tick_s]";
  for (const char* key : {"render_latency_s", "plan_latency_s", "goal_latency_s"})
    if (!(value(key) >= 0.0)) return std::string(key) + ": must be >= 0";
  return "";
}

double TimingContract::value(const std::string& key) const {
  if (key == "tick_s") return tick_s;
  if (key == "depth_rate_hz") return depth_rate_hz;
  if (key == "render_latency_s") return render_latency_s;
  if (key == "plan_latency_s") return plan_latency_s;
  if (key == "mission_rate_hz") return mission_rate_hz;
  if (key == "goal_latency_s") return goal_latency_s;
  throw std::logic_error("TimingContract: no key '" + key + "'");
}

void TimingContract::require(const std::string& key, double v, const std::string& other_file,
                             const std::string& file_key) const {
  const double c = value(key);
  if (std::abs(v - c) <= 1e-9 * std::max(1.0, std::abs(c))) return;
  const std::string unit = unitOfKey(key);
  throw ConfigError(other_file, file_key,
                    formatNumber(v) + (unit.empty() ? "" : " " + unit) + " disagrees with the timing contract " +
                        file + ": " + key + " = " + formatNumber(c) + (unit.empty() ? "" : " " + unit) +
                        " (leave the key out to use the contract, or change the contract)");
}

double TimingContract::agreed(const std::string& key, const YamlReader& reader, const std::string& file_key) const {
  if (reader.has(file_key)) require(key, reader.getDouble(file_key), reader.file(), reader.fullKey(file_key));
  return value(key);
}

TimingContract loadTimingContract(const YamlReader& r) {
  ConfigSchema s;
  s.number("tick_s").required().number("depth_rate_hz").required().string("depth_camera").required()
      .number("render_latency_s").required().number("plan_latency_s").required()
      .number("mission_rate_hz").required().number("goal_latency_s").required();
  s.check(r);
  TimingContract t;
  t.tick_s = r.getDouble("tick_s");
  t.depth_rate_hz = r.getDouble("depth_rate_hz");
  t.depth_camera = r.getString("depth_camera");
  t.render_latency_s = r.getDouble("render_latency_s");
  t.plan_latency_s = r.getDouble("plan_latency_s");
  t.mission_rate_hz = r.getDouble("mission_rate_hz");
  t.goal_latency_s = r.getDouble("goal_latency_s");
  t.file = r.file();
  r.throwIfInvalid(t.validate());
  return t;
}

TimingContract loadTimingContractFile(const std::string& path) { return loadTimingContract(YamlReader::fromFile(path)); }

TimingContract loadTimingContractOrDefault(const std::string& path) {
  return loadTimingContractFile(path.empty() ? packageDataPath("config/timing.yaml") : path);
}

}  // namespace agri_fly
