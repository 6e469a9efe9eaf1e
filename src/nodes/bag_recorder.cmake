agri_fly_add_node(bag_recorder SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bag_recorder_node.cpp MODULES common)
