# Plants moving in the wind: branch oscillators, leaf flutter, fruit pendulums (docs/sway.md).
agri_fly_add_module(sway
  SOURCES canopy_sway.cpp
  DEPS agri_fly_common agri_fly_wind)

agri_fly_add_gtest(test_sway
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/sway/test_canopy_sway.cpp
  DEPS agri_fly_sway)
