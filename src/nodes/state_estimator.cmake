agri_fly_add_node(state_estimator SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/state_estimator_node.cpp MODULES common sensors estimation mission)
