#include "agri_fly/common/content_digest.h"

#include <cstdio>
#include <fstream>

namespace agri_fly {

ContentDigest& ContentDigest::add(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash_ ^= bytes[i];
    hash_ *= 0x100000001b3ull;  // FNV-1a 64 prime
  }
  return *this;
}

ContentDigest& ContentDigest::add(const std::string& text) {
  const std::uint64_t length = text.size();
  add(&length, sizeof(length));
  return add(text.data(), text.size());
}

bool ContentDigest::addFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) add(buffer, static_cast<std::size_t>(in.gcount()));
  return true;
}

std::string ContentDigest::hex() const {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(hash_));
  return hex;
}

}  // namespace agri_fly
