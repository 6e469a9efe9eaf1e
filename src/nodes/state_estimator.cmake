agri_fly_add_node_library(state_estimator SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/state_estimator_node_class.cpp
                          MODULES common sensors estimation mission)
agri_fly_add_node(state_estimator SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/state_estimator_node.cpp
                  MODULES common sensors estimation mission LIBS agri_fly_node_state_estimator)
