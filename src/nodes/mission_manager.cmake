agri_fly_add_node(mission_manager SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mission_manager_node.cpp ${CMAKE_CURRENT_SOURCE_DIR}/node_watch.cpp MODULES common dynamics plants scene mission)
