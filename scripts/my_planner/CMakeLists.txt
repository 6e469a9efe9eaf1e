# Only for building my_planner in a catkin workspace: a Python node needs nothing compiled.
cmake_minimum_required(VERSION 3.10)
project(my_planner)
find_package(catkin REQUIRED)
catkin_package()
catkin_install_python(PROGRAMS nodes/my_planner DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
