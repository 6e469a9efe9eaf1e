agri_fly_add_node(depth_planner SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/depth_planner_node.cpp MODULES common planning mission)
