#include "agri_fly/common/part.h"

namespace agri_fly {

namespace {
constexpr const char* kPartTypeNames[kPartTypeCount] = {"ground", "trunk", "branch", "leaf",
                                                        "fruit",  "flower", "structure"};
}

const char* partTypeName(PartType type) {
  const int index = static_cast<int>(type);
  return index >= 0 && index < kPartTypeCount ? kPartTypeNames[index] : "unknown";
}

bool parsePartType(const std::string& name, PartType* type) {
  for (int i = 0; i < kPartTypeCount; ++i) {
    if (name == kPartTypeNames[i]) {
      *type = static_cast<PartType>(i);
      return true;
    }
  }
  return false;
}

}  // namespace agri_fly
