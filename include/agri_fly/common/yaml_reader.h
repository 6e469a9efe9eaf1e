#pragma once
// Typed, path-aware access to YAML configuration files.
//
// Every accessor takes a dotted key ("position.natural_frequency_radps") and throws ConfigError
// naming the file and the full key when the value is missing or has the wrong type, so nodes can
// fail fast with a message a user can act on.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "agri_fly/common/config_error.h"

namespace YAML {
class Node;
}

namespace agri_fly {

class YamlReader {
 public:
  /// Parses `path`. Throws ConfigError(path, "", reason) when the file is missing or malformed.
  static YamlReader fromFile(const std::string& path);
  /// Parses YAML text; `origin` names it in errors (e.g. "<string>" or a ROS parameter name).
  static YamlReader fromString(const std::string& text, const std::string& origin = "<string>");

  YamlReader(const YamlReader&);
  YamlReader& operator=(const YamlReader&);
  ~YamlReader();

  /// The file (or origin) these values came from.
  const std::string& file() const { return file_; }
  /// The key prefix of this reader ("" at the root).
  const std::string& prefix() const { return prefix_; }

  bool has(const std::string& key) const;
  /// What a key holds; kMissing when it is absent.
  enum class Kind { kMissing, kNull, kScalar, kList, kMap };
  Kind kind(const std::string& key) const;
  /// A reader rooted at a sub-map; errors keep naming the full key.
  YamlReader child(const std::string& key) const;
  /// Elements of a sequence as readers (keys "list[0]", "list[1]", ...).
  std::vector<YamlReader> sequence(const std::string& key) const;
  /// Keys of a map (in file order).
  std::vector<std::string> keys(const std::string& key = "") const;

  /// Required values. Numbers must be finite.
  double getDouble(const std::string& key) const;
  int getInt(const std::string& key) const;
  bool getBool(const std::string& key) const;
  std::string getString(const std::string& key) const;
  Eigen::Vector3d getVector3(const std::string& key) const;
  std::vector<double> getDoubleList(const std::string& key) const;

  /// Optional values: the default when the key is absent; an error when present but malformed.
  double getDouble(const std::string& key, double fallback) const;
  int getInt(const std::string& key, int fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  Eigen::Vector3d getVector3(const std::string& key, const Eigen::Vector3d& fallback) const;

  /// The full dotted key for a key relative to this reader.
  std::string fullKey(const std::string& key) const;
  /// Throws ConfigError naming this file and `key`.
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  /// Throws ConfigError for a params struct's validate() reason (nothing when it is empty): a
  /// reason that starts with a key ("rows: must be >= 1") names that key below this reader, any
  /// other reason names this reader's own key. See splitKeyedReason().
  void throwIfInvalid(const std::string& reason) const;

 private:
  YamlReader(std::shared_ptr<const YAML::Node> root, std::string file, std::string prefix);
  YAML::Node lookup(const std::string& key, bool required) const;

  std::shared_ptr<const YAML::Node> node_;
  std::string file_;
  std::string prefix_;
};

/// A validate() reason split into the key it starts with and the rest: "blocks[0].rows: must be
/// >= 1" -> {"blocks[0].rows", "must be >= 1"}. A reason that does not start with a key (letters,
/// digits, '_', '.', '[', ']' then ": ") has an empty key. This is the one place a reason is
/// turned back into a key.
struct KeyedReason {
  std::string key, reason;
};
KeyedReason splitKeyedReason(const std::string& reason);

/// Throws ConfigError(file, key, reason) unless `reason` is empty. Bridges a params struct's
/// validate() (which returns the reason it is unusable) to the error a node reports; the key a
/// reason starts with (splitKeyedReason) is appended to `key`.
void throwIfInvalid(const std::string& reason, const std::string& file, const std::string& key = "");

}  // namespace agri_fly
