#pragma once
// For tests of configuration errors: the message a call throws.
#include <string>

#include "agri_fly/common/config_error.h"

namespace agri_fly {
namespace test_support {

/// what() of the ConfigError `f` throws, or "" when it throws none.
template <typename F>
std::string configErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace test_support
}  // namespace agri_fly
