#pragma once
// The keys a YAML configuration map may hold, with their types and ranges, checked in one pass
// before a loader reads its values: a misspelt key is an error naming the nearest valid key
// instead of a value that silently keeps its default. Errors are ConfigErrors, "file: key: reason".
//
// Units are part of the key names (SI, docs/configuration.md): `_s`, `_hz`, `_m`, `_mps`, `_deg`,
// ... A number's unit is taken from its key's suffix and printed with its range; a value written
// with a unit ("20 ms") is refused, and a key whose stem is valid but whose unit suffix is not
// ("plan_latency_ms") is answered with the key that is.
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace agri_fly {

class YamlReader;

/// The interval a number must lie in (each bound open or closed).
struct ConfigRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  static ConfigRange any() { return {}; }
  static ConfigRange atLeast(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
  static ConfigRange above(double v) { return {v, std::numeric_limits<double>::infinity(), true, false}; }
  static ConfigRange positive() { return above(0.0); }
  static ConfigRange nonNegative() { return atLeast(0.0); }
  static ConfigRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static ConfigRange halfOpen(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)

  bool contains(double v) const;
  /// "must be > 0 s", "must be in [0, 1)" (`unit` may be empty).
  std::string describe(const std::string& unit) const;
};

class ConfigSchema {
 public:
  enum class Type { kNumber, kInteger, kBool, kString, kNumberList, kStringList, kMap, kMapList, kAny };

  ConfigSchema();
  ConfigSchema(const ConfigSchema&);
  ConfigSchema& operator=(const ConfigSchema&);
  ~ConfigSchema();

  /// A finite number in `range`, in the unit of its key's suffix.
  ConfigSchema& number(const std::string& key, ConfigRange range = ConfigRange::any());
  /// An integer in `range`.
  ConfigSchema& integer(const std::string& key, ConfigRange range = ConfigRange::any());
  ConfigSchema& boolean(const std::string& key);
  /// A string; when `choices` is not empty, one of them.
  ConfigSchema& string(const std::string& key, std::vector<std::string> choices = {});
  /// A list of numbers, each in `range`; `size` > 0 fixes the length (3 for a vector).
  ConfigSchema& numbers(const std::string& key, std::size_t size = 0, ConfigRange range = ConfigRange::any());
  ConfigSchema& strings(const std::string& key);
  /// A map checked against `child`.
  ConfigSchema& map(const std::string& key, const ConfigSchema& child);
  /// A list of maps, each checked against `element`.
  ConfigSchema& mapList(const std::string& key, const ConfigSchema& element);
  /// A value of any shape, checked by its loader (e.g. a species name or a weighted map).
  ConfigSchema& any(const std::string& key);
  /// Makes the key added last required (absent: "missing").
  ConfigSchema& required();
  /// Accepts keys this schema does not name (a map whose keys are data, e.g. species weights).
  ConfigSchema& openKeys();

  /// Checks the map `reader` is rooted at; throws ConfigError on the first problem, in file order.
  void check(const YamlReader& reader) const;

  /// The keys this schema names, in declaration order.
  std::vector<std::string> keys() const;

 private:
  struct Entry;
  Entry& add(const std::string& key, Type type);
  void checkValue(const YamlReader& reader, const std::string& key, const Entry& e) const;

  std::vector<std::shared_ptr<Entry>> entries_;
  bool open_ = false;
};

/// The unit a key's suffix names ("s" for "timeout_s", "m/s" for "_mps"), "" if it names none.
std::string unitOfKey(const std::string& key);

/// Levenshtein distance (insertions, deletions, substitutions) between two strings.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The reason for an unknown key: the valid key nearest to it when one is near enough (at most
/// a third of its length away, or the same stem with another unit), else the valid keys.
std::string unknownKeyReason(const std::string& key, const std::vector<std::string>& valid);

}  // namespace agri_fly
