# Thin ROS wrappers over the core. Each node's build lives in src/nodes/<node>.cmake, which
# calls agri_fly_add_node(); a node whose core modules are not being built is skipped.

add_library(agri_fly_ros_conversions ros_conversions.cpp)
target_include_directories(agri_fly_ros_conversions PUBLIC ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
target_link_libraries(agri_fly_ros_conversions PUBLIC agri_fly_common ${catkin_LIBRARIES})
add_dependencies(agri_fly_ros_conversions ${PROJECT_NAME}_generate_messages_cpp)
# Every node links it: an install space without it has no working node.
install(TARGETS agri_fly_ros_conversions
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# agri_fly_add_node(<name> SOURCES ... MODULES ... [LIBS ...])
function(agri_fly_add_node name)
  cmake_parse_arguments(ARG "" "" "SOURCES;MODULES;LIBS" ${ARGN})
  agri_fly_has_modules(available ${ARG_MODULES})
  if(NOT available)
    message(STATUS "agri_fly: skipping node ${name} (needs modules: ${ARG_MODULES})")
    return()
  endif()
  set(module_targets)
  foreach(m ${ARG_MODULES})
    list(APPEND module_targets agri_fly_${m})
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(${name} agri_fly_ros_conversions ${module_targets} ${ARG_LIBS} ${catkin_LIBRARIES})
  add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

file(GLOB AGRI_FLY_NODE_CMAKE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT AGRI_FLY_NODE_CMAKE_FILES)
foreach(node_file ${AGRI_FLY_NODE_CMAKE_FILES})
  include(${node_file})
endforeach()
