#pragma once
// A digest of the source code that builds scenes (the scene, plant and common modules), made
// when agri_fly is built (cmake/code_digest.cmake): part of the scene cache's key, so a changed
// generator never reads a scene built by the old one.

namespace agri_fly {

/// 16 hex digits.
const char* sceneCodeDigest();

}  // namespace agri_fly
