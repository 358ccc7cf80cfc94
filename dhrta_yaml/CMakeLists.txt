cmake_minimum_required(VERSION 3.0.2)
project(dhrta_yaml)

find_package(catkin REQUIRED)
find_package(yaml-cpp REQUIRED)

# Header only: include/dhrta_yaml/field_reader.h.
catkin_package(INCLUDE_DIRS include)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
