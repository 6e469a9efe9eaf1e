#include "agri_fly/common/strict_input.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "agri_fly/common/config_error.h"

namespace agri_fly {

std::string readRegularFile(const std::string& path, std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(path, "", "is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw ConfigError(path, "", "not a regular file (a FIFO, device or socket is not read)");
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    std::ostringstream why;
    why << "file is " << st.st_size << " bytes; at most " << max_bytes << " are read";
    throw ConfigError(path, "", why.str());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  // Read at most one byte past the limit: a file that grew after stat() is still refused.
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.peek() != std::char_traits<char>::eof()) throw ConfigError(path, "", "file changed while it was read");
  return text;
}

std::string lowerCaseExtension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

// Follows the parse to know the JSON path of every value, so that the two errors the DOM parser
// cannot attribute (a repeated key, a number overflow) name their key.
class PathTrackingChecker : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit PathTrackingChecker(const std::string& origin) : origin_(origin) {}

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override {
    element();
    frames_.push_back(Frame{true, {}, "", -1});
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    element();
    frames_.push_back(Frame{false, {}, "", -1});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return true;
  }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) throw ConfigError(origin_, path(false), "duplicate key (each key may appear once)");
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& e) override {
    if (e.id == 406)  // out_of_range.406: a number literal beyond a double
      throw ConfigError(origin_, path(true), "number " + last_token + " is out of the range of a double");
    throw ConfigError(origin_, "", std::string("malformed JSON at byte ") + std::to_string(position) + ": " + e.what());
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;  ///< object: the key of the value being read
    long index;       ///< array: the index of the last element started
  };

  bool element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  // `next`: the value whose first token is being read has not been counted in its array yet.
  std::string path(bool next) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.object) {
        if (!f.key.empty()) p += (p.empty() ? "" : ".") + f.key;
      } else {
        const long index = f.index + ((next && i + 1 == frames_.size()) ? 1 : 0);
        if (index >= 0) p += "[" + std::to_string(index) + "]";
      }
    }
    return p;
  }

  const std::string& origin_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parseJsonStrict(const std::string& text, const std::string& origin) {
  PathTrackingChecker checker(origin);
  nlohmann::json::sax_parse(text, &checker);
  // The text is known good now: the DOM parse cannot fail.
  return nlohmann::json::parse(text);
}

}  // namespace agri_fly
