# Cascaded controller (position -> attitude -> rate -> mixer), ROS-free.
agri_fly_add_module(control
  SOURCES mixer.cpp cascaded_controller.cpp control_input_matcher.cpp
  DEPS agri_fly_common agri_fly_dynamics)

# The closed-loop tests fly the lead's QuadcopterDynamics; the noisy one reads the gyro from ImuModel.
agri_fly_add_gtest(test_control
  SOURCES ${PROJECT_SOURCE_DIR}/test/unit/control/test_mixer.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/control/test_controller.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/control/test_closed_loop.cpp
          ${PROJECT_SOURCE_DIR}/test/unit/control/test_control_input_matcher.cpp
  DEPS agri_fly_control agri_fly_sensors)

# Benchmark: full control ticks per second on one core (scripts/bench_controller).
agri_fly_add_bench(controller DEPS agri_fly_control)
