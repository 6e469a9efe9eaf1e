agri_fly_add_node_library(controller SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/controller_node_class.cpp
                          MODULES common dynamics control)
agri_fly_add_node(controller SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/controller_node.cpp MODULES common dynamics control
                  LIBS agri_fly_node_controller)
