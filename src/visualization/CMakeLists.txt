# Marker geometry for rviz (ROS-free): the planner's pyramids, plan and candidates, the scene's
# triangles. Built whenever planning and scene are; the nodes convert it to visualization_msgs.
agri_fly_add_module(visualization SOURCES planner_markers.cpp scene_markers.cpp part_markers.cpp
                    DEPS agri_fly_common agri_fly_planning agri_fly_scene)

agri_fly_add_gtest(test_visualization SOURCES ${PROJECT_SOURCE_DIR}/test/unit/visualization/test_markers.cpp
                   DEPS agri_fly_visualization)
