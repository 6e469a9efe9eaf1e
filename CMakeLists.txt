cmake_minimum_required(VERSION 3.16)
project(agri_fly LANGUAGES CXX C)

# One catkin package. The ROS-free core (src/<module>) can also be built on its own with
# -DAGRI_FLY_CORE_ONLY=ON, which needs neither catkin nor a ROS install.
option(AGRI_FLY_CORE_ONLY "Build only the ROS-free core libraries and their gtests" OFF)
set(AGRI_FLY_ALL_MODULES common dynamics sensors wind sway simulation control estimation planning plants scene render mission lidar)
set(AGRI_FLY_MODULES "${AGRI_FLY_ALL_MODULES}" CACHE STRING
    "Core modules to build (a subset speeds up work on one module; nodes needing a missing module are skipped)")
# A build folder whose list was the complete list of its day meant "everything", so it gets the
# modules added since (a chosen subset is left alone). The complete lists before this record existed:
set(agri_fly_complete_1 "common;dynamics;sensors;simulation;control;estimation;planning;plants;scene;render;mission")
set(agri_fly_complete_2 "${agri_fly_complete_1};lidar")
set(agri_fly_complete_3 "common;dynamics;sensors;wind;simulation;control;estimation;planning;plants;scene;render;mission;lidar")
foreach(former AGRI_FLY_COMPLETE_MODULES_CONFIGURED agri_fly_complete_1 agri_fly_complete_2 agri_fly_complete_3)
  if(DEFINED ${former} AND "${AGRI_FLY_MODULES}" STREQUAL "${${former}}")
    set(AGRI_FLY_MODULES "${AGRI_FLY_ALL_MODULES}" CACHE STRING "" FORCE)
  endif()
endforeach()
set(AGRI_FLY_COMPLETE_MODULES_CONFIGURED "${AGRI_FLY_ALL_MODULES}" CACHE INTERNAL "the complete module list this folder was configured with")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

set(AGRI_FLY_MESSAGE_DEPS std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs)
set(AGRI_FLY_ROS_COMPONENTS roscpp roslib rosbag topic_tools tf2 tf2_ros tf2_eigen cv_bridge image_transport nodelet pluginlib
    message_generation ${AGRI_FLY_MESSAGE_DEPS})

if(NOT AGRI_FLY_CORE_ONLY)
  find_package(catkin REQUIRED COMPONENTS ${AGRI_FLY_ROS_COMPONENTS})
  file(GLOB AGRI_FLY_MSG_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
  file(GLOB AGRI_FLY_SRV_FILES RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
  add_message_files(FILES ${AGRI_FLY_MSG_FILES})
  if(AGRI_FLY_SRV_FILES)
    add_service_files(FILES ${AGRI_FLY_SRV_FILES})
  endif()
  generate_messages(DEPENDENCIES ${AGRI_FLY_MESSAGE_DEPS})
  set(AGRI_FLY_EXPORTED_LIBRARIES)
  foreach(module ${AGRI_FLY_MODULES})
    list(APPEND AGRI_FLY_EXPORTED_LIBRARIES agri_fly_${module})
  endforeach()
  # Sourcing setup.bash puts ROS on loopback unless ROS_IP / ROS_HOSTNAME is set (docs/configuration.md).
  catkin_add_env_hooks(50.agri_fly_loopback SHELLS sh DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/env-hooks)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES ${AGRI_FLY_EXPORTED_LIBRARIES}
    CATKIN_DEPENDS roscpp nodelet message_runtime ${AGRI_FLY_MESSAGE_DEPS}
    DEPENDS EIGEN3)
  set(AGRI_FLY_TESTING ${CATKIN_ENABLE_TESTING})
else()
  enable_testing()
  find_package(GTest REQUIRED)
  set(AGRI_FLY_TESTING ON)
endif()

include(cmake/agri_fly.cmake)

foreach(module ${AGRI_FLY_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# The rviz marker geometry is built whenever the modules it draws are (like render's scene glue),
# not a module of its own in AGRI_FLY_MODULES.
agri_fly_has_modules(agri_fly_visualization_inputs planning scene)
if(agri_fly_visualization_inputs)
  add_subdirectory(src/visualization)
endif()

if(AGRI_FLY_TESTING)
  include(cmake/header_check.cmake)
endif()

# Every shipped config and scene file against the loader that reads it (needs every module).
agri_fly_has_modules(agri_fly_all_modules_built ${AGRI_FLY_ALL_MODULES})
if(agri_fly_all_modules_built)
  set(agri_fly_module_targets)
  foreach(module ${AGRI_FLY_ALL_MODULES})
    list(APPEND agri_fly_module_targets agri_fly_${module})
  endforeach()
  agri_fly_add_gtest(test_shipped_configs SOURCES ${PROJECT_SOURCE_DIR}/test/unit/config/test_shipped_configs.cpp
                     DEPS ${agri_fly_module_targets} yaml-cpp)
endif()

if(NOT AGRI_FLY_CORE_ONLY)
  add_subdirectory(src/nodes)
  if(AGRI_FLY_TESTING)
    add_subdirectory(test)
  endif()
  install(FILES nodelet_plugins.xml planner_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  install(DIRECTORY launch config scenes models rviz scripts
          DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} USE_SOURCE_PERMISSIONS)
  install(DIRECTORY include/agri_fly/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
endif()
