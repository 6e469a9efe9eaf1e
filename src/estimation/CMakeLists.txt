agri_fly_add_module(estimation
  SOURCES error_state_filter.cpp imu_gps_estimator.cpp estimator_config.cpp
  DEPS agri_fly_common agri_fly_sensors)

# Benchmark: IMU predictions/s and GPS updates/s on one core (scripts/bench_estimator).
agri_fly_add_bench(estimator DEPS agri_fly_estimation)

agri_fly_add_gtest(test_estimation
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/estimation/figure8_truth.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/estimation/test_error_state_filter.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/estimation/test_estimator_faults.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/estimation/test_estimator_config.cpp
  DEPS agri_fly_estimation)

# The Monte-Carlo consistency test is its own binary so it gets its own time budget.
agri_fly_add_gtest(test_estimation_consistency
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/estimation/figure8_truth.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/estimation/test_estimator_consistency.cpp
  DEPS agri_fly_estimation)
