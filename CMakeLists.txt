# Top-level CMakeLists.txt of the dhrta catkin workspace: the repository root is
# the source space, so `catkin_make --source .` (what `make build` runs) builds
# every package below it.  The body is catkin's own toplevel.cmake, included
# rather than symlinked so the file survives a clone on any machine.
cmake_minimum_required(VERSION 3.0.2)
project(dhrta_workspace NONE)
include(/usr/share/catkin/cmake/toplevel.cmake)
