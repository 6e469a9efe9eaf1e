agri_fly_add_module(sensors
  SOURCES imu_model.cpp gps_model.cpp sensor_config.cpp
  DEPS agri_fly_common)

agri_fly_add_gtest(test_sensors
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/sensors/test_sensors.cpp
  DEPS agri_fly_sensors)
