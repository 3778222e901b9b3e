#include <exception>

#include <ros/ros.h>

#include "frontier_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "frontier_node");
  coexplore::FrontierNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  // ros::spin(), except that an exception escaping a callback (roscpp's own message handling,
  // a time computation under a hostile /clock) is logged and the node goes on
  while (ros::ok())
  {
    try
    {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.1));
    }
    catch (const std::exception& e)
    {
      ROS_ERROR_STREAM_THROTTLE(10.0, "frontier_node: a callback failed: " << e.what());
    }
  }
  return 0;
}
