cmake_minimum_required(VERSION 3.0.2)
project(dhrta_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs nav_msgs diagnostic_msgs
  actionlib_msgs)

# Every .msg / .srv / .action in msg/, srv/ and action/ (no FILES list: each package
# adds its own files).
add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
add_action_files(DIRECTORY action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs diagnostic_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs nav_msgs diagnostic_msgs actionlib_msgs)
