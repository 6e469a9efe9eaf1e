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

add_executable(bench_dynamics_tool bench_dynamics.cpp)
target_link_libraries(bench_dynamics_tool agri_fly_dynamics)
if(NOT AGRI_FLY_CORE_ONLY)
  install(TARGETS bench_dynamics_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  set_target_properties(bench_dynamics_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
