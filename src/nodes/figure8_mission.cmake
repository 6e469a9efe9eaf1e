agri_fly_add_node(figure8_mission SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/figure8_mission_node.cpp MODULES common dynamics mission)
