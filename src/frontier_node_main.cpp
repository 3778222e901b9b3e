#include <ros/ros.h>

#include "frontier_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "frontier_node");
  coexplore::FrontierNode node(ros::NodeHandle(), ros::NodeHandle("~"));
  ros::spin();
  return 0;
}
