agri_fly_add_node(controller SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/controller_node.cpp MODULES common dynamics control)
