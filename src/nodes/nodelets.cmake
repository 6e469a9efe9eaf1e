# All nodes that can run as nodelets, in one plugin library (see nodelet_plugins.xml); the node
# classes come from their libraries (agri_fly_node_*), shared with the stand-alone processes.
# The modules are the union of those libraries' (this file is read before some of their own).
agri_fly_has_modules(agri_fly_nodelet_modules_available common dynamics sensors simulation control estimation plants
                     scene mission)
if(agri_fly_nodelet_modules_available)
  add_library(agri_fly_nodelets ${CMAKE_CURRENT_SOURCE_DIR}/nodelets.cpp)
  target_include_directories(agri_fly_nodelets PRIVATE ${PROJECT_SOURCE_DIR}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(agri_fly_nodelets agri_fly_node_quadcopter_sim agri_fly_node_controller
                        agri_fly_node_state_estimator ${catkin_LIBRARIES})
  add_dependencies(agri_fly_nodelets ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS agri_fly_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()
