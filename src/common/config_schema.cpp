#include "agri_fly/common/config_schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "agri_fly/common/yaml_reader.h"

namespace agri_fly {

namespace {

// Key suffix -> unit, longest suffixes first so "_mps2" is not read as "_mps" or "_s".
const std::vector<std::pair<std::string, std::string>>& unitSuffixes() {
  static const std::vector<std::pair<std::string, std::string>> table = {
      {"_per_s", "1/s"}, {"_mps2", "m/s^2"}, {"_radps", "rad/s"}, {"_mps", "m/s"},   {"_sqrts", "per sqrt(s)"}, {"_deg", "deg"},
      {"_rad", "rad"},    {"_hz", "Hz"},       {"_px", "px"},     {"_ns", "ns"},             {"_m", "m"},
      {"_s", "s"},        {"_g", "g"}};
  return table;
}

// The key without its unit suffix ("plan_latency_s" -> "plan_latency").
std::string stemOfKey(const std::string& key) {
  for (const auto& [suffix, unit] : unitSuffixes())
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return key.substr(0, key.size() - suffix.size());
  // Units a config must not use (it is SI throughout): the stem still finds the SI key.
  for (const std::string suffix : {"_ms", "_us", "_cm", "_mm", "_km", "_kmh", "_min", "_h", "_khz", "_percent"})
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return key.substr(0, key.size() - suffix.size());
  return key;
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// A scalar that starts like a number and goes on with letters: "20 ms", "0.02s".
bool looksLikeNumberWithUnit(const std::string& text) {
  std::size_t used = 0;
  try {
    std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used > 0 && used < text.size();
}

}  // namespace

bool ConfigRange::contains(double v) const {
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string ConfigRange::describe(const std::string& unit) const {
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return "must be in " + std::string(min_open ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) +
           (max_open ? ")" : "]") + u;
  if (has_min) return std::string("must be ") + (min_open ? "> " : ">= ") + formatNumber(min) + u;
  if (has_max) return std::string("must be ") + (max_open ? "< " : "<= ") + formatNumber(max) + u;
  return "must be finite";
}

struct ConfigSchema::Entry {
  std::string key;
  Type type = Type::kAny;
  ConfigRange range;
  std::size_t size = 0;
  std::vector<std::string> choices;
  std::shared_ptr<ConfigSchema> child;
  bool required = false;
};

ConfigSchema::ConfigSchema() = default;
ConfigSchema::ConfigSchema(const ConfigSchema&) = default;
ConfigSchema& ConfigSchema::operator=(const ConfigSchema&) = default;
ConfigSchema::~ConfigSchema() = default;

ConfigSchema::Entry& ConfigSchema::add(const std::string& key, Type type) {
  // Declaring a key twice is a bug in the loader's schema, not in the user's file.
  for (const auto& e : entries_)
    if (e->key == key) throw std::logic_error("ConfigSchema: key '" + key + "' declared twice");
  if (key.empty() || key.find('.') != std::string::npos)
    throw std::logic_error("ConfigSchema: '" + key + "' is not a plain key (nest with map())");
  entries_.push_back(std::make_shared<Entry>());
  entries_.back()->key = key;
  entries_.back()->type = type;
  return *entries_.back();
}

ConfigSchema& ConfigSchema::number(const std::string& key, ConfigRange range) {
  add(key, Type::kNumber).range = range;
  return *this;
}
ConfigSchema& ConfigSchema::integer(const std::string& key, ConfigRange range) {
  add(key, Type::kInteger).range = range;
  return *this;
}
ConfigSchema& ConfigSchema::boolean(const std::string& key) {
  add(key, Type::kBool);
  return *this;
}
ConfigSchema& ConfigSchema::string(const std::string& key, std::vector<std::string> choices) {
  add(key, Type::kString).choices = std::move(choices);
  return *this;
}
ConfigSchema& ConfigSchema::numbers(const std::string& key, std::size_t size, ConfigRange range) {
  Entry& e = add(key, Type::kNumberList);
  e.size = size;
  e.range = range;
  return *this;
}
ConfigSchema& ConfigSchema::strings(const std::string& key) {
  add(key, Type::kStringList);
  return *this;
}
ConfigSchema& ConfigSchema::map(const std::string& key, const ConfigSchema& child) {
  add(key, Type::kMap).child = std::make_shared<ConfigSchema>(child);
  return *this;
}
ConfigSchema& ConfigSchema::mapList(const std::string& key, const ConfigSchema& element) {
  add(key, Type::kMapList).child = std::make_shared<ConfigSchema>(element);
  return *this;
}
ConfigSchema& ConfigSchema::any(const std::string& key) {
  add(key, Type::kAny);
  return *this;
}
ConfigSchema& ConfigSchema::required() {
  if (entries_.empty()) throw std::logic_error("ConfigSchema: required() before any key");
  entries_.back()->required = true;
  return *this;
}
ConfigSchema& ConfigSchema::openKeys() {
  open_ = true;
  return *this;
}

std::vector<std::string> ConfigSchema::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e->key);
  return out;
}

void ConfigSchema::checkValue(const YamlReader& r, const std::string& key, const Entry& e) const {
  using Kind = YamlReader::Kind;
  const Kind kind = r.kind(key);
  const std::string unit = unitOfKey(key);
  auto checkNumber = [&](const std::string& k, double v) {
    if (!e.range.contains(v)) r.fail(k, e.range.describe(unit) + ", got " + formatNumber(v));
  };
  switch (e.type) {
    case Type::kNumber:
    case Type::kInteger: {
      if (kind == Kind::kScalar && e.type == Type::kNumber) {
        const std::string text = r.getString(key);
        if (looksLikeNumberWithUnit(text))
          r.fail(key, "expected a plain number" + (unit.empty() ? std::string() : " in " + unit) +
                          " (the unit is in the key's name), got '" + text + "'");
      }
      const double v = e.type == Type::kNumber ? r.getDouble(key) : static_cast<double>(r.getInt(key));
      checkNumber(key, v);
      break;
    }
    case Type::kBool: r.getBool(key); break;
    case Type::kString: {
      const std::string v = r.getString(key);
      if (!e.choices.empty() && std::find(e.choices.begin(), e.choices.end(), v) == e.choices.end())
        r.fail(key, "'" + v + "' is not one of: " + join(e.choices));
      break;
    }
    case Type::kNumberList: {
      const std::vector<double> v = r.getDoubleList(key);
      if (e.size > 0 && v.size() != e.size)
        r.fail(key, "expected " + std::to_string(e.size) + " numbers, got " + std::to_string(v.size()));
      for (std::size_t i = 0; i < v.size(); ++i) checkNumber(key + "[" + std::to_string(i) + "]", v[i]);
      break;
    }
    case Type::kStringList: {
      if (kind != Kind::kList) r.fail(key, "expected a list of strings");
      const std::vector<YamlReader> items = r.sequence(key);
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (items[i].kind("") != Kind::kScalar) r.fail(key + "[" + std::to_string(i) + "]", "expected a string");
      }
      break;
    }
    case Type::kMap: e.child->check(r.child(key)); break;
    case Type::kMapList: {
      if (kind != Kind::kList) r.fail(key, "expected a list");
      const std::vector<YamlReader> items = r.sequence(key);
      for (std::size_t i = 0; i < items.size(); ++i) {
        if (items[i].kind("") != Kind::kMap) r.fail(key + "[" + std::to_string(i) + "]", "expected a map");
        e.child->check(items[i]);
      }
      break;
    }
    case Type::kAny: break;
  }
}

void ConfigSchema::check(const YamlReader& reader) const {
  const std::vector<std::string> valid = keys();
  // An empty file is an empty map: only the required keys can be missing.
  const std::vector<std::string> present =
      reader.kind("") == YamlReader::Kind::kMap ? reader.keys() : std::vector<std::string>{};
  for (const std::string& key : present) {
    const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e->key == key; });
    if (it == entries_.end()) {
      if (open_) continue;
      reader.fail(key, unknownKeyReason(key, valid));
    }
    checkValue(reader, key, **it);
  }
  for (const auto& e : entries_)
    if (e->required && std::find(present.begin(), present.end(), e->key) == present.end()) reader.fail(e->key, "missing");
}

std::string unitOfKey(const std::string& key) {
  for (const auto& [suffix, unit] : unitSuffixes())
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  return "";
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string unknownKeyReason(const std::string& key, const std::vector<std::string>& valid) {
  if (valid.empty()) return "unknown key (this map takes no keys)";
  // The same quantity in another unit: say which unit the valid key takes.
  const std::string stem = stemOfKey(key);
  for (const auto& v : valid) {
    if (v != key && stemOfKey(v) == stem && !unitOfKey(v).empty())
      return "unknown key; did you mean '" + v + "'? (in " + unitOfKey(v) + ")";
  }
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& v : valid) {
    const std::size_t d = editDistance(key, v);
    if (d < best_distance) {
      best_distance = d;
      best = v;
    }
  }
  if (best_distance <= std::max<std::size_t>(2, key.size() / 3)) return "unknown key; did you mean '" + best + "'?";
  return "unknown key; valid keys: " + join(valid);
}

}  // namespace agri_fly
