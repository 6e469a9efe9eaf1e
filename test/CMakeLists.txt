# rostests (nodes and whole missions, headless, lockstep). Each file here is one rostest; the
# unit gtests are registered by their modules (src/<module>/CMakeLists.txt).
find_package(rostest REQUIRED)
file(GLOB AGRI_FLY_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/rostest/*.test)
list(SORT AGRI_FLY_ROSTESTS)
foreach(test_file ${AGRI_FLY_ROSTESTS})
  add_rostest(${test_file})
endforeach()
