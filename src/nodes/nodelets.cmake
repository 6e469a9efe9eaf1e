# All nodes that can run as nodelets, in one plugin library (see nodelet_plugins.xml).
agri_fly_has_modules(agri_fly_nodelet_modules_available common simulation control estimation plants scene mission)
if(agri_fly_nodelet_modules_available)
  add_library(agri_fly_nodelets ${CMAKE_CURRENT_SOURCE_DIR}/nodelets.cpp)
  target_include_directories(agri_fly_nodelets PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(agri_fly_nodelets agri_fly_ros_conversions agri_fly_simulation agri_fly_control agri_fly_estimation agri_fly_scene agri_fly_mission ${catkin_LIBRARIES})
  add_dependencies(agri_fly_nodelets ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS agri_fly_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()
