#pragma once
// Whole-file writes that a crash or a full disk never leave half done: reports, annotations and
// images are written to a temporary file beside the target and renamed over it.
#include <string>

namespace agri_fly {

/// Writes `bytes` to `path` through `<path>.tmp` and a rename, creating missing parent folders.
/// Readers see either the old file or the whole new one. On failure throws std::runtime_error
/// reading "<path>: <reason>" and leaves no temporary file behind.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace agri_fly
