cmake_minimum_required(VERSION 3.0.2)
project(wallfollow_ros1)
find_package(catkin REQUIRED)
catkin_package()
catkin_install_python(PROGRAMS scripts/wallfollow_node
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
