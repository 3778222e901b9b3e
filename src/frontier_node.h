// frontier_node: frontiers and robot-to-frontier wavefront distances of the merged map.
#ifndef COEXPLORE_FRONTIER_NODE_H
#define COEXPLORE_FRONTIER_NODE_H

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "coexplore/frontier_cycle.h"
#include "coexplore/trail_set.h"

namespace coexplore
{

/**
 * @brief Subscribes `map`, looks up every robot in tf, and publishes `coexplore/frontiers`
 * (FrontierArray) and `coexplore/frontier_markers` (MarkerArray) for each valid map.
 */
class FrontierNode
{
public:
  FrontierNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~FrontierNode();

  /** @brief Robot names in the order of the distance rows. */
  const std::vector<std::string>& robots() const { return robots_; }

private:
  void mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& map);
  /** @brief Applies a map_msgs/OccupancyGridUpdate to the last full map and processes that. */
  void updateCallback(const map_msgs::OccupancyGridUpdate::ConstPtr& update);
  /**
   * Looks up robot @p index's base frame in the map frame at @p stamp (waiting up to
   * ~transform_timeout of wall time), else its latest pose; false (and a throttled error) when
   * there is none.
   */
  bool lookupRobot(std::size_t index, const std::string& map_frame, const ros::Time& stamp,
                   geometry_msgs::Pose& pose);
  /** @brief ~trail_spacing: every robot's latest pose in the last map's frame, onto the trails. */
  void trailTimerCallback(const ros::TimerEvent& event);
  /** @brief Offers (@p x, @p y) of robot @p index to the trails when ~trail_spacing from the
   * robot's last sample (the rule of the trails before TrailSet, which then keeps one per square). */
  void extendTrail(std::size_t index, double x, double y);
  /** @brief Empties the trails and every robot's last sample (a new map frame, or the start). */
  void resetTrails();

  ros::NodeHandle nh_;
  ros::Subscriber map_sub_;
  ros::Subscriber update_sub_;
  nav_msgs::OccupancyGrid::Ptr last_map_;  ///< last valid full map, with the updates since applied
  ros::Publisher frontiers_pub_;
  ros::Publisher markers_pub_;
  tf2_ros::Buffer tf_buffer_;
  /// tf is received on a queue and thread of our own (as tf2_ros's dedicated thread does), so that
  /// an exception in tf2_ros's callback is caught instead of ending the process: a /clock jump
  /// back by more than 2^31 s makes it throw "Duration is out of dual 32-bit range", and then
  /// throw for every later message (its last update time is never reset), so the listener is
  /// rebuilt (the buffer is kept).
  ros::CallbackQueue tf_queue_;
  ros::NodeHandle tf_nh_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::atomic<bool> tf_running_{true};
  std::thread tf_thread_;

  std::vector<std::string> robots_;
  std::vector<std::string> robot_frames_;  ///< tf frame of each robot, same order as robots_
  double min_frontier_size_m_;
  /// ~end_unknown_area (m²): with no frontier of min_frontier_size left, the smaller ones with this
  /// much open unknown behind them (FrontierCycleOptions::end_open_unknown); inf: off
  double end_unknown_area_m2_;
  double footprint_radius_m_;  ///< ~footprint_radius (m); 0 = v1 (no configuration space)
  double view_distance_m_;     ///< ~view_distance (m)
  /// ~end_view_distance (m): the end pass retries viewpoints on every cell out to this
  /// (FrontierCycleOptions::end_view_distance); 0: off
  double end_view_distance_m_;
  double robot_clear_radius_m_;  ///< ~robot_clear_radius (m): robots' mapped bodies freed; 0 = off
  /// ~trail_spacing (m): the robots' paths are kept as points, one per square of this diagonal, and, with
  /// ~robot_clear_radius, their mapped bodies freed along them (a teammate's lidar maps a robot
  /// where it stood; FrontierCycle::run's trail); 0 = off
  double trail_spacing_m_;
  /// every robot's path in trail_frame_ (trail_set.h: bounded by the area driven); null when off.
  /// Declared before the timer that fills it, so it outlives the timer.
  std::unique_ptr<TrailSet> trails_;
  ros::Timer trail_timer_;  ///< exists only with trails_
  std::vector<std::array<double, 2>> trail_samples_;  ///< per robot, its last sample offered (NaN: none)
  std::string trail_frame_;  ///< frame of the trails' points (the last map's); a new one starts them anew
  std::vector<Cell> trail_cells_;  ///< the trails on the current map (reused buffer)
  double transform_timeout_;
  bool publish_cells_;
  bool publish_markers_;
  FrontierCycleOptions options_;
  FrontierCycle cycle_;
  FrontierCycleResult result_;
  std::vector<Cell> robot_cells_;
  std::string last_map_problem_;
  ros::WallTime last_map_problem_time_;
};

}  // namespace coexplore

#endif  // COEXPLORE_FRONTIER_NODE_H
