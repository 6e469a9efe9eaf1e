#pragma once
// FNV-1a 64 content digests: cheap, stable across machines and runs, and enough to tell two
// versions of a file (or of a scene's inputs) apart. Not a cryptographic hash.
#include <cstddef>
#include <cstdint>
#include <string>

namespace agri_fly {

class ContentDigest {
 public:
  /// Adds raw bytes.
  ContentDigest& add(const void* data, std::size_t size);
  /// Adds a string's bytes and its length (so "ab" + "c" differs from "a" + "bc").
  ContentDigest& add(const std::string& text);
  /// Adds a file's bytes. Returns false (adding nothing) if the file cannot be read.
  bool addFile(const std::string& path);

  std::uint64_t value() const { return hash_; }
  /// 16 lower-case hex digits.
  std::string hex() const;

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
};

}  // namespace agri_fly
