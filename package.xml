<?xml version="1.0"?>
<package format="3">
  <name>coexplore</name>
  <version>0.1.0</version>
  <description>
    Multi-robot frontier exploration after "coExplore: Combining multiple rankings for
    multi-robot exploration": a C++ frontier/wavefront core with a roscpp node, a rospy
    allocator with coExplore, co122 and baselines, a stage-like 2D simulator, and an
    evaluation tool.
  </description>
  <maintainer email="coexplore-dev@example.org">coexplore developers</maintainer>
  <license>BSD-3-Clause</license>
  <url type="website">https://github.com/coexplore/coexplore</url>

  <!-- Exactly what the code uses (CMakeLists.txt, src/*.cpp, src/coexplore, launch/, test/).
       Every key resolves on Debian 12: `make rosdep-check`. Optional, not declared:
       python3-distributed (dask; only the dask scheduler option of coexplore bench, imported on demand),
       python3-skimage (bench/frontier_bench.py only). -->
  <buildtool_depend>catkin</buildtool_depend>

  <!-- C++: frontier_node (roscpp) and the pybind11 module coexplore._core -->
  <build_depend>message_generation</build_depend>
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <build_depend>roscpp</build_depend>
  <build_depend>nav_msgs</build_depend>
  <build_depend>map_msgs</build_depend>
  <build_depend>visualization_msgs</build_depend>
  <build_depend>tf2</build_depend>
  <build_depend>tf2_ros</build_depend>
  <build_depend>tf2_geometry_msgs</build_depend>
  <!-- the messages (msg/*.msg) use these; downstream packages get them through catkin_package -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- run time: frontier_node's libraries and the rospy nodes' imports -->
  <exec_depend>roscpp</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>map_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>tf2</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_geometry_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-rospkg</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-numpy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-scipy</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-yaml</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-matplotlib</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-pil</exec_depend>
  <exec_depend condition="$ROS_PYTHON_VERSION == 3">python3-tqdm</exec_depend>
  <!-- launch files: roslaunch runs them, sim.launch starts rviz and (record:=true) rosbag -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-pytest</test_depend>
  <test_depend condition="$ROS_PYTHON_VERSION == 3">python3-hypothesis</test_depend>
</package>
