# rostests (nodes and whole missions, headless, lockstep). Each file in rostest/ is one rostest; the
# unit gtests are registered by their modules (src/<module>/CMakeLists.txt).
find_package(rostest REQUIRED)
file(GLOB AGRI_FLY_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/rostest/*.test)
list(SORT AGRI_FLY_ROSTESTS)
foreach(test_file ${AGRI_FLY_ROSTESTS})
  add_rostest(${test_file})
endforeach()

# The node classes' glue, in one gtest process under rostest (rostest/glue/, outside the glob above
# so that it runs once): test_node_glue.cpp.
if(TARGET agri_fly_node_controller AND TARGET agri_fly_node_state_estimator)
  add_rostest_gtest(test_node_glue rostest/glue/node_glue.test rostest/glue/test_node_glue.cpp)
  target_link_libraries(test_node_glue agri_fly_node_controller agri_fly_node_state_estimator yaml-cpp
                        ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
endif()
