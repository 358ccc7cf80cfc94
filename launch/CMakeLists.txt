# dhrta_bringup: the mission launch files and the rviz view (no code).
cmake_minimum_required(VERSION 3.0.2)
project(dhrta_bringup)

find_package(catkin REQUIRED)
catkin_package()

install(FILES mission.launch auv.launch mission.rviz README.md
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
