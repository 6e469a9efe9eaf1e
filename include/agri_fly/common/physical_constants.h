#pragma once
// Physical constants used across modules (one definition, so every module flies in the same world).

namespace agri_fly {

/// Standard gravity [m/s^2] (the conventional value of the CGPM, 1901).
constexpr double kGravity = 9.80665;

}  // namespace agri_fly
