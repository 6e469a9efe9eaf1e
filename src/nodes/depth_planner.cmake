agri_fly_add_node(depth_planner SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/depth_planner_node.cpp ${CMAKE_CURRENT_SOURCE_DIR}/marker_msgs.cpp
                  MODULES common planning mission visualization)

# The planners loadable by class name (planner_plugins.xml, exported in package.xml).
agri_fly_has_modules(agri_fly_planner_plugin_modules_available common planning)
if(agri_fly_planner_plugin_modules_available)
  add_library(agri_fly_planner_plugins ${CMAKE_CURRENT_SOURCE_DIR}/planner_plugins.cpp)
  target_include_directories(agri_fly_planner_plugins PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(agri_fly_planner_plugins agri_fly_planning ${catkin_LIBRARIES})
  install(TARGETS agri_fly_planner_plugins LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()
