#pragma once
// Errors raised while reading configuration, always naming where the bad value came from.
#include <stdexcept>
#include <string>

namespace agri_fly {

/// Thrown for unusable configuration: a missing, malformed or out-of-range value.
/// what() reads "<file>: <key>: <reason>" so a user can fix the input without reading code.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& reason)
      : std::runtime_error(format(file, key, reason)), file_(file), key_(key), reason_(reason) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, const std::string& key, const std::string& reason) {
    std::string out = file.empty() ? std::string("<input>") : file;
    if (!key.empty()) out += ": " + key;
    return out + ": " + reason;
  }
  std::string file_, key_, reason_;
};

}  // namespace agri_fly
