#pragma once
// Reading user-supplied input files defensively: only a regular file, of bounded size, is read
// (a FIFO or /dev/zero would block or never end), and JSON is parsed strictly (a duplicate key
// or a number that does not fit a double is an error naming its key, not a silent last-wins or
// an exception without the file). Errors are ConfigErrors, "file: key: reason".
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace agri_fly {

/// The whole content of the regular file at `path`. Throws ConfigError(path, "", reason) when it
/// does not exist, is a directory or not a regular file (FIFO, device, socket), cannot be read,
/// or is larger than max_bytes.
std::string readRegularFile(const std::string& path, std::size_t max_bytes);

/// Parses JSON text; `origin` names it in errors. Throws ConfigError with the JSON path of the
/// offending key (e.g. "waypoints[2].position[0]") for a duplicate key or a number outside the
/// range of a double, and with the parser's message for malformed text.
nlohmann::json parseJsonStrict(const std::string& text, const std::string& origin);

/// The file's extension, lower-cased, with its dot (".json"), or "" when it has none.
std::string lowerCaseExtension(const std::string& path);

}  // namespace agri_fly
