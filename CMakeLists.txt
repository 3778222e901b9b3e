cmake_minimum_required(VERSION 3.10)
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
find_package(catkin REQUIRED COMPONENTS
  roscpp
  std_msgs
  geometry_msgs
  nav_msgs
  visualization_msgs
  tf2
  tf2_ros
  message_generation
)
find_package(pybind11 CONFIG REQUIRED)

catkin_python_setup()

add_message_files(FILES Frontier.msg FrontierArray.msg Assignment.msg)
generate_messages(DEPENDENCIES ${COEXPLORE_MSG_DEPS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES coexplore_core
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs nav_msgs visualization_msgs tf2 tf2_ros message_runtime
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
pybind11_add_module(_core ${COEXPLORE_BINDING_SOURCES})
target_link_libraries(_core PRIVATE coexplore_core)
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

# Install
install(TARGETS coexplore_core frontier_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS _core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(DIRECTORY include/coexplore/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config worlds rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
file(GLOB COEXPLORE_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/*)
catkin_install_python(PROGRAMS ${COEXPLORE_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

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
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
endif()
