#include "agri_fly/common/yaml_reader.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

namespace agri_fly {

namespace {
std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string item;
  while (std::getline(ss, item, '.')) {
    if (!item.empty()) parts.push_back(item);
  }
  return parts;
}
}  // namespace

YamlReader::YamlReader(std::shared_ptr<const YAML::Node> root, std::string file, std::string prefix)
    : node_(std::move(root)), file_(std::move(file)), prefix_(std::move(prefix)) {}
YamlReader::YamlReader(const YamlReader&) = default;
YamlReader& YamlReader::operator=(const YamlReader&) = default;
YamlReader::~YamlReader() = default;

YamlReader YamlReader::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), path);
}

YamlReader YamlReader::fromString(const std::string& text, const std::string& origin) {
  try {
    auto root = std::make_shared<YAML::Node>(YAML::Load(text));
    if (!root->IsMap() && !root->IsNull()) throw ConfigError(origin, "", "top level must be a map");
    return YamlReader(root, origin, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, "", std::string("malformed YAML: ") + e.what());
  }
}

std::string YamlReader::fullKey(const std::string& key) const {
  if (prefix_.empty()) return key;
  if (key.empty()) return prefix_;
  return prefix_ + "." + key;
}

void YamlReader::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(file_, fullKey(key), reason);
}

YAML::Node YamlReader::lookup(const std::string& key, bool required) const {
  // Walk with const access and reset(): yaml-cpp's non-const operator[] inserts keys and its
  // assignment operator overwrites the referenced node instead of rebinding the handle.
  YAML::Node current;
  current.reset(*node_);
  for (const auto& part : splitKey(key)) {
    const YAML::Node& view = current;
    if (!view.IsMap() || !view[part]) {
      if (required) fail(key, "missing");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    YAML::Node next = view[part];
    current.reset(next);
  }
  return current;
}

bool YamlReader::has(const std::string& key) const { return lookup(key, false).IsDefined(); }

YamlReader::Kind YamlReader::kind(const std::string& key) const {
  const YAML::Node n = lookup(key, false);
  if (!n.IsDefined()) return Kind::kMissing;
  if (n.IsMap()) return Kind::kMap;
  if (n.IsSequence()) return Kind::kList;
  if (n.IsScalar()) return Kind::kScalar;
  return Kind::kNull;
}

void YamlReader::throwIfInvalid(const std::string& reason) const {
  if (reason.empty()) return;
  const KeyedReason k = splitKeyedReason(reason);
  fail(k.key, k.reason);
}

YamlReader YamlReader::child(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsMap()) fail(key, "expected a map");
  return YamlReader(std::make_shared<YAML::Node>(n), file_, fullKey(key));
}

std::vector<YamlReader> YamlReader::sequence(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsSequence()) fail(key, "expected a list");
  std::vector<YamlReader> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(YamlReader(std::make_shared<YAML::Node>(n[i]), file_,
                             fullKey(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> YamlReader::keys(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsMap()) fail(key, "expected a map");
  std::vector<std::string> out;
  for (const auto& kv : n) out.push_back(kv.first.as<std::string>());
  return out;
}

double YamlReader::getDouble(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  double value = 0.0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number");
  }
  if (!std::isfinite(value)) fail(key, "must be finite");
  return value;
}

int YamlReader::getInt(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    return n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer");
  }
}

bool YamlReader::getBool(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string YamlReader::getString(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.as<std::string>();
}

std::vector<double> YamlReader::getDoubleList(const std::string& key) const {
  YAML::Node n = lookup(key, true);
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string element_key = key + "[" + std::to_string(i) + "]";
    try {
      out.push_back(n[i].as<double>());
    } catch (const YAML::Exception&) {
      fail(element_key, "expected a number");
    }
    if (!std::isfinite(out.back())) fail(element_key, "must be finite");
  }
  return out;
}

Eigen::Vector3d YamlReader::getVector3(const std::string& key) const {
  const std::vector<double> v = getDoubleList(key);
  if (v.size() != 3) fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

double YamlReader::getDouble(const std::string& key, double fallback) const {
  return has(key) ? getDouble(key) : fallback;
}
int YamlReader::getInt(const std::string& key, int fallback) const { return has(key) ? getInt(key) : fallback; }
bool YamlReader::getBool(const std::string& key, bool fallback) const {
  return has(key) ? getBool(key) : fallback;
}
std::string YamlReader::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? getString(key) : fallback;
}
Eigen::Vector3d YamlReader::getVector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return has(key) ? getVector3(key) : fallback;
}

KeyedReason splitKeyedReason(const std::string& reason) {
  const std::size_t colon = reason.find(": ");
  if (colon == std::string::npos || colon == 0) return {"", reason};
  for (std::size_t i = 0; i < colon; ++i) {
    const char c = reason[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']')) return {"", reason};
  }
  return {reason.substr(0, colon), reason.substr(colon + 2)};
}

void throwIfInvalid(const std::string& reason, const std::string& file, const std::string& key) {
  if (reason.empty()) return;
  const KeyedReason k = splitKeyedReason(reason);
  const std::string full = key.empty() ? k.key : k.key.empty() ? key : key + "." + k.key;
  throw ConfigError(file, full, k.reason);
}

}  // namespace agri_fly
