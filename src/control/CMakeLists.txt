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

add_executable(bench_controller_tool bench_controller.cpp)
target_link_libraries(bench_controller_tool agri_fly_control)
if(NOT AGRI_FLY_CORE_ONLY)
  install(TARGETS bench_controller_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  set_target_properties(bench_controller_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
