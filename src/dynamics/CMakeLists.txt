find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)

agri_fly_add_module(dynamics
  SOURCES airframe.cpp quadcopter_dynamics.cpp
  DEPS agri_fly_common ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_include_directories(agri_fly_dynamics PUBLIC ${urdfdom_INCLUDE_DIRS})

agri_fly_add_gtest(test_dynamics
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/dynamics/test_quadcopter_dynamics.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/dynamics/test_airframe.cpp
  DEPS agri_fly_dynamics)

# Benchmark: dynamics steps per second on one core (scripts/bench_dynamics).
agri_fly_add_bench(dynamics DEPS agri_fly_dynamics)
