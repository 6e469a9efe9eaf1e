agri_fly_add_module(common
  SOURCES yaml_reader.cpp config_schema.cpp package_paths.cpp timing_contract.cpp
          polynomial_trajectory.cpp geodetic.cpp tick_clock.cpp part.cpp triangle_mesh.cpp
          atomic_file.cpp pinhole_intrinsics.cpp content_digest.cpp strict_input.cpp run_root.cpp solar_position.cpp
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)

agri_fly_add_gtest(test_common
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/common/test_yaml_reader.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_config_schema.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_timing_and_paths.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_polynomial_trajectory.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_geodetic_and_ticks.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_solar_position.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_atomic_file.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_rotation.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_pinhole_intrinsics.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_strict_input.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/common/test_run_root.cpp
  DEPS agri_fly_common)
