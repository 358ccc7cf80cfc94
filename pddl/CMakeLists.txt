# dhrta_pddl: the domain, the example missions and problems (data only).
cmake_minimum_required(VERSION 3.0.2)
project(dhrta_pddl)

find_package(catkin REQUIRED)
catkin_package()

install(FILES dhrta_auv.pddl README.md DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY missions examples DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
