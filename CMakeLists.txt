cmake_minimum_required(VERSION 3.13)
project(coexplore)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)

# Sanitizer builds (make sanitize): -DCOEXPLORE_SANITIZE=ON
option(COEXPLORE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(COEXPLORE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

set(COEXPLORE_MSG_DEPS std_msgs geometry_msgs)
# What the C++ code includes (frontier_node) and what the messages need; the Python-only
# dependencies (rospy, actionlib, ...) are exec_depends in package.xml.
find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  map_msgs
  message_generation
  nav_msgs
  roscpp
  std_msgs
  tf2
  tf2_geometry_msgs
  tf2_ros
  visualization_msgs
)
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

add_message_files(FILES Frontier.msg FrontierArray.msg Assignment.msg SimStats.msg TeamReport.msg)
generate_messages(DEPENDENCIES ${COEXPLORE_MSG_DEPS})

# coexplore_core and its headers are ROS-free: downstream packages need only the messages' deps.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES coexplore_core
  CATKIN_DEPENDS geometry_msgs message_runtime std_msgs
)

# ROS-free core: every source in src/core/
file(GLOB COEXPLORE_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
add_library(coexplore_core ${COEXPLORE_CORE_SOURCES})
target_include_directories(coexplore_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)

# roscpp frontier node (thin wrapper over the core)
add_executable(frontier_node src/frontier_node_main.cpp src/frontier_node.cpp src/ros_conversions.cpp)
target_include_directories(frontier_node PRIVATE ${PROJECT_SOURCE_DIR}/src ${catkin_INCLUDE_DIRS})
target_link_libraries(frontier_node coexplore_core ${catkin_LIBRARIES})
add_dependencies(frontier_node ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# pybind11 module coexplore._core, placed next to the Python package in devel and install space
file(GLOB COEXPLORE_BINDING_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/bindings*.cpp)
# catkin_lint does not know pybind11_add_module, so it reports _core as an undefined target.
#catkin_lint: ignore_once undefined_target
pybind11_add_module(_core ${COEXPLORE_BINDING_SOURCES})
target_link_libraries(_core PRIVATE coexplore_core)
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

# Install
install(TARGETS coexplore_core frontier_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
#catkin_lint: ignore_once undefined_target
install(TARGETS _core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(DIRECTORY include/coexplore/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
# In the `make build` workspace the top-level entries are symlinks into the checkout, and
# install() copies a symlink as a link: install from the checkout itself, so that the install
# space holds files and works without the checkout (test/install/test_install_space.py).
set(COEXPLORE_CHECKOUT ${PROJECT_SOURCE_DIR})
if(IS_SYMLINK ${PROJECT_SOURCE_DIR}/package.xml)
  #catkin_lint: skip
  get_filename_component(COEXPLORE_CHECKOUT ${PROJECT_SOURCE_DIR}/package.xml REALPATH)
  get_filename_component(COEXPLORE_CHECKOUT ${COEXPLORE_CHECKOUT} DIRECTORY)
endif()
install(DIRECTORY ${COEXPLORE_CHECKOUT}/config ${COEXPLORE_CHECKOUT}/launch ${COEXPLORE_CHECKOUT}/rviz
  ${COEXPLORE_CHECKOUT}/worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} USE_SOURCE_PERMISSIONS)
# catkin_package() installed package.xml the same way: replace the link with the file. The
# DESTDIR staging directory is only known at install time, from the environment (catkin_lint
# flags every $ENV use; this one is CMake's own install convention).
#catkin_lint: ignore_once env_var
install(CODE "file(REMOVE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/package.xml\")")
install(FILES ${COEXPLORE_CHECKOUT}/package.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Node entry points (rosrun coexplore <name>) and the coexplore command, also on PATH (bin/).
# The sources say `#!/usr/bin/env python3`, which works from a checkout but runs whichever
# python3 comes first on PATH; catkin_install_python only rewrites `env python` shebangs, so the
# copies installed get `#!${PYTHON_EXECUTABLE}` (ROS's Python) here first. The devel-space
# relays catkin_install_python writes already start with `#!${PYTHON_EXECUTABLE}`.
# catkin_lint cannot follow the copies, so it reports scripts/* as executable but not installed;
# bench/*.py are developer tools run from the checkout (bench/README.md).
#catkin_lint: ignore uninstalled_script
set(COEXPLORE_NODE_SCRIPTS allocator_node comm_relay_node map_merge_node recorder_node return_node rviz_node sim_node world_frames coexplore)
set(COEXPLORE_SCRIPT_DIR ${CMAKE_CURRENT_BINARY_DIR}/coexplore_scripts)
foreach(script ${COEXPLORE_NODE_SCRIPTS})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/${script})
  file(READ ${PROJECT_SOURCE_DIR}/scripts/${script} script_text)
  string(REGEX REPLACE "^#![^\n]*" "#!${PYTHON_EXECUTABLE}" script_text "${script_text}")
  file(WRITE ${COEXPLORE_SCRIPT_DIR}/${script} "${script_text}")
endforeach()
catkin_install_python(PROGRAMS
  ${COEXPLORE_SCRIPT_DIR}/allocator_node
  ${COEXPLORE_SCRIPT_DIR}/comm_relay_node
  ${COEXPLORE_SCRIPT_DIR}/map_merge_node
  ${COEXPLORE_SCRIPT_DIR}/recorder_node
  ${COEXPLORE_SCRIPT_DIR}/return_node
  ${COEXPLORE_SCRIPT_DIR}/rviz_node
  ${COEXPLORE_SCRIPT_DIR}/sim_node
  ${COEXPLORE_SCRIPT_DIR}/world_frames
  ${COEXPLORE_SCRIPT_DIR}/coexplore
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS ${COEXPLORE_SCRIPT_DIR}/coexplore
  DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})

# Tests
if(CATKIN_ENABLE_TESTING)
  file(GLOB COEXPLORE_GTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/gtest/test_*.cpp)
  foreach(test_source ${COEXPLORE_GTESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source})
    # Debian's catkin links gtest without its main
    target_link_libraries(${test_name} coexplore_core gtest_main)
    target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/test/gtest)
  endforeach()

  find_package(rostest REQUIRED)
  file(GLOB COEXPLORE_ROSTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ros/*.test)
  foreach(rostest_file ${COEXPLORE_ROSTESTS})
    add_rostest(${rostest_file} DEPENDENCIES frontier_node _core)
  endforeach()

  find_package(roslaunch REQUIRED)
  # example_real_team.launch starts packages Debian 12 does not have (slam_toolbox, move_base,
  # multirobot_map_merge) by default: checked with the coexplore stand-ins its rostest uses.
  foreach(launch_file explore.launch frontier_node.launch sim.launch)
    roslaunch_add_file_check(launch/${launch_file} USE_TEST_DEPENDENCIES)
  endforeach()
  # issue 24: limited communication adds comm_relay_node; decentralised includes
  # robot_team.launch once per robot (recursively), comm_return a return_node per robot
  roslaunch_add_file_check(launch/sim.launch USE_TEST_DEPENDENCIES
    coordination:=decentralised comm_range:=5 robots:=3 comm_return:=true)
  roslaunch_add_file_check(launch/robot_team.launch USE_TEST_DEPENDENCIES robots:=2)
  roslaunch_add_file_check(launch/example_real_team.launch USE_TEST_DEPENDENCIES
    slam:=false move_base:=false map_merge:=coexplore)
  # The real-stack launch files start upstream packages (move_base, slam_gmapping,
  # slam_toolbox, multirobot_map_merge, explore_lite) that are neither in Debian 12 nor in
  # package.xml (rosdep could not resolve them). roslaunch-check fails on a package it cannot
  # find ("cannot find package [move_base]") and, where it is installed, on one package.xml does
  # not declare ("Missing package dependencies"), so both machines check our own wiring with
  # the upstream nodes switched off; test/ros/real_stack.test runs the real thing where the
  # upstream packages are installed (and skips with a message elsewhere).
  roslaunch_add_file_check(launch/robot_real.launch USE_TEST_DEPENDENCIES
    robot:=robot_0 slam:=none move_base:=false)
  roslaunch_add_file_check(launch/team_real.launch USE_TEST_DEPENDENCIES
    robots:=3 slam:=none move_base:=false map_merge:=coexplore)
  roslaunch_add_file_check(launch/real_stack_sim.launch USE_TEST_DEPENDENCIES
    slam:=none move_base:=false map_merge:=coexplore)
endif()
