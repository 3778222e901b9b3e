#include "frontier_node.h"

#include <cmath>
#include <limits>

#include <coexplore/FrontierArray.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "ros_conversions.h"

namespace coexplore
{

namespace
{
std::vector<std::string> readRobots(ros::NodeHandle& pnh)
{
  std::vector<std::string> robots;
  if (pnh.getParam("robots", robots) && !robots.empty())
    return robots;
  int count = 1;
  pnh.param("robot_count", count, 1);
  if (count < 1)
  {
    ROS_WARN("~robot_count must be >= 1, got %d; using 1", count);
    count = 1;
  }
  for (int i = 0; i < count; ++i)
    robots.push_back("robot_" + std::to_string(i));
  return robots;
}

FrontierCycleOptions readOptions(ros::NodeHandle& pnh)
{
  FrontierCycleOptions o;
  int threshold = kDefaultOccupiedThreshold;
  pnh.param("occupied_threshold", threshold, kDefaultOccupiedThreshold);
  if (threshold < 1 || threshold > 101)
  {
    ROS_WARN("~occupied_threshold must be in 1..101, got %d; using %d", threshold, kDefaultOccupiedThreshold);
    threshold = kDefaultOccupiedThreshold;
  }
  o.occupied_threshold = threshold;
  int downsample = 1;
  pnh.param("distance_downsample", downsample, 1);
  if (downsample < 1)
  {
    ROS_WARN("~distance_downsample must be >= 1, got %d; using 1", downsample);
    downsample = 1;
  }
  o.distance_downsample = downsample;
  return o;
}
}  // namespace

FrontierNode::FrontierNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), tf_listener_(tf_buffer_), robots_(readRobots(pnh)), options_(readOptions(pnh)), cycle_(options_)
{
  pnh.param<std::string>("robot_base_frame", robot_base_frame_, "base_link");
  pnh.param("min_frontier_size", min_frontier_size_m_, 0.5);
  if (!(min_frontier_size_m_ >= 0.0) || !std::isfinite(min_frontier_size_m_))
  {
    ROS_WARN("~min_frontier_size must be a non-negative length in metres, got %f; using 0.5", min_frontier_size_m_);
    min_frontier_size_m_ = 0.5;
  }
  pnh.param("transform_timeout", transform_timeout_, 0.2);
  pnh.param("publish_cells", publish_cells_, false);
  pnh.param("publish_markers", publish_markers_, true);
  frontiers_pub_ = nh_.advertise<coexplore::FrontierArray>("coexplore/frontiers", 1);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("coexplore/frontier_markers", 1);
  map_sub_ = nh_.subscribe("map", 1, &FrontierNode::mapCallback, this);
  std::string names;
  for (const auto& r : robots_)
    names += (names.empty() ? "" : ", ") + r;
  ROS_INFO("frontier_node: robots [%s], min_frontier_size %.2f m, distance_downsample %d", names.c_str(),
           min_frontier_size_m_, options_.distance_downsample);
}

bool FrontierNode::lookupRobot(const std::string& robot, const std::string& map_frame, const ros::Time& stamp,
                               geometry_msgs::Pose& pose)
{
  const std::string frame = robot + "/" + robot_base_frame_;
  try
  {
    // Prefer the pose at the map's stamp, polled on the wall clock: under a paused (lockstep)
    // /clock a tf timeout measured in ROS time would never expire. Fall back to the latest pose.
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(transform_timeout_);
    bool at_stamp = tf_buffer_.canTransform(map_frame, frame, stamp);
    while (!at_stamp && ros::WallTime::now() < deadline && ros::ok())
    {
      ros::WallDuration(0.002).sleep();
      at_stamp = tf_buffer_.canTransform(map_frame, frame, stamp);
    }
    const geometry_msgs::TransformStamped t =
        tf_buffer_.lookupTransform(map_frame, frame, at_stamp ? stamp : ros::Time(0));
    pose.position.x = t.transform.translation.x;
    pose.position.y = t.transform.translation.y;
    pose.position.z = t.transform.translation.z;
    pose.orientation = t.transform.rotation;
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    ROS_ERROR_THROTTLE(5.0, "frontier_node: no transform %s -> %s (%s); %s gets infinite distances",
                       map_frame.c_str(), frame.c_str(), e.what(), robot.c_str());
    return false;
  }
}

void FrontierNode::mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  const std::string problem = occupancyGridProblem(*map);
  if (!problem.empty())
  {
    // Throttled per kind of problem, so a different fault is reported at once.
    const ros::WallTime now = ros::WallTime::now();
    if (problem.substr(0, 12) != last_map_problem_.substr(0, 12) || (now - last_map_problem_time_).toSec() > 5.0)
    {
      ROS_ERROR("frontier_node: dropping map on topic %s: %s", map_sub_.getTopic().c_str(), problem.c_str());
      last_map_problem_ = problem;
      last_map_problem_time_ = now;
    }
    return;
  }
  const GridView grid = gridView(*map);
  const double res = map->info.resolution;
  options_.min_size = static_cast<std::size_t>(std::ceil(min_frontier_size_m_ / res - 1e-9));
  cycle_ = FrontierCycle(options_);

  coexplore::FrontierArray out;
  out.header = map->header;
  out.robot_names = robots_;
  robot_cells_.assign(robots_.size(), Cell{ -1, -1 });
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < robots_.size(); ++i)
  {
    geometry_msgs::Pose pose;
    pose.position.x = pose.position.y = pose.position.z = nan;
    pose.orientation.w = 1.0;
    if (lookupRobot(robots_[i], map->header.frame_id, map->header.stamp, pose))
    {
      const Cell c = pointToCell(map->info, pose.position.x, pose.position.y);
      if (!grid.contains(c))
        ROS_ERROR_THROTTLE(5.0, "frontier_node: %s at (%.2f, %.2f) lies outside the map; it gets infinite distances",
                           robots_[i].c_str(), pose.position.x, pose.position.y);
      else if (isOccupied(grid.at(c.row, c.col), options_.occupied_threshold))
        ROS_ERROR_THROTTLE(5.0, "frontier_node: %s at (%.2f, %.2f) stands in an occupied cell; it gets infinite "
                                "distances",
                           robots_[i].c_str(), pose.position.x, pose.position.y);
      robot_cells_[i] = c;
    }
    out.robot_poses.push_back(pose);
  }

  cycle_.run(grid, robot_cells_, result_);
  out.frontiers.reserve(result_.frontiers.size());
  for (const GridFrontier& f : result_.frontiers)
    out.frontiers.push_back(toMsg(f, map->info, publish_cells_));
  out.distances.resize(result_.distances.size());
  for (std::size_t k = 0; k < result_.distances.size(); ++k)
    out.distances[k] = result_.distances[k] * res;  // cells -> metres; inf stays inf
  frontiers_pub_.publish(out);
  if (publish_markers_ && markers_pub_.getNumSubscribers() > 0)
    markers_pub_.publish(frontierMarkers(result_.frontiers, *map));
}

}  // namespace coexplore
