#include "frontier_node.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <boost/make_shared.hpp>
#include <coexplore/FrontierArray.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "ros_conversions.h"

namespace coexplore
{

namespace
{
/// s (ROS time) between the trails' tf lookups (~trail_spacing): 0.045 m at the robots' 0.45 m/s
constexpr double kTrailPeriod = 0.1;

// XML-RPC type checks for readParam: roscpp's param() silently falls back to the default for a
// value of the wrong type (and rounds doubles given for ints), which hides typos in launch files.
bool hasType(const XmlRpc::XmlRpcValue& v, int)
{
  return v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
bool hasType(const XmlRpc::XmlRpcValue& v, double)
{
  return v.getType() == XmlRpc::XmlRpcValue::TypeDouble || v.getType() == XmlRpc::XmlRpcValue::TypeInt;
}
bool hasType(const XmlRpc::XmlRpcValue& v, bool)
{
  return v.getType() == XmlRpc::XmlRpcValue::TypeBoolean;
}
bool hasType(const XmlRpc::XmlRpcValue& v, const std::string&)
{
  return v.getType() == XmlRpc::XmlRpcValue::TypeString;
}

std::string describe(const XmlRpc::XmlRpcValue& v)
{
  std::ostringstream out;
  v.write(out);
  return v.getType() == XmlRpc::XmlRpcValue::TypeString ? "'" + out.str() + "'" : out.str();
}

/** @brief ~name if set and of type T, else @p fallback (with a warning naming the parameter when set
 * to something else). */
template <typename T>
T readParam(const ros::NodeHandle& pnh, const std::string& name, const T& fallback, const char* expected)
{
  XmlRpc::XmlRpcValue raw;
  if (!pnh.getParam(name, raw))
    return fallback;
  T value = fallback;
  if (!hasType(raw, fallback) || !pnh.getParam(name, value))
  {
    ROS_WARN("~%s must be %s, got %s; using the default", name.c_str(), expected, describe(raw).c_str());
    return fallback;
  }
  return value;
}

/** @brief ~robots: a count N (robot_0 ... robot_{N-1}) or a list of namespaces; [''] is one robot
 * without a namespace (explore_lite's setup). The old name ~robot_count is still read. */
std::vector<std::string> readRobots(ros::NodeHandle& pnh)
{
  std::vector<std::string> robots;
  XmlRpc::XmlRpcValue raw;
  int count = 1;
  if (pnh.getParam("robots", raw))
  {
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt)
    {
      count = static_cast<int>(raw);
      if (count < 1)
      {
        ROS_WARN("~robots must be >= 1, got %d; using 1", count);
        count = 1;
      }
    }
    else if (raw.getType() == XmlRpc::XmlRpcValue::TypeArray && pnh.getParam("robots", robots))
    {
      if (robots.size() == 1 && robots[0].empty())
        return robots;  // one robot without a namespace
      // Empty or repeated names would make FrontierArrays that allocator_node rejects.
      std::set<std::string> seen;
      std::vector<std::string> unique;
      for (std::string r : robots)
      {
        while (!r.empty() && r.front() == '/')
          r.erase(0, 1);
        if (!r.empty() && seen.insert(r).second)
          unique.push_back(r);
      }
      if (unique.size() != robots.size())
        ROS_WARN("~robots: dropped %zu empty or repeated name(s)", robots.size() - unique.size());
      if (!unique.empty())
        return unique;
      ROS_WARN("~robots has no usable name; using 1 robot");
    }
    else
      ROS_WARN("~robots must be a robot count or a list of robot names, got %s; using 1 robot",
               describe(raw).c_str());
  }
  else if (pnh.hasParam("robot_count"))
  {
    ROS_WARN("~robot_count is deprecated: set ~robots (a count or a list of names)");
    count = readParam(pnh, "robot_count", 1, "an integer >= 1");
    if (count < 1)
    {
      ROS_WARN("~robot_count must be >= 1, got %d; using 1", count);
      count = 1;
    }
  }
  robots.clear();
  for (int i = 0; i < count; ++i)
    robots.push_back("robot_" + std::to_string(i));
  return robots;
}

/** @brief Each robot's base frame: ~robot_base_frames (full names, one per robot) if given, else
 * ~robot_base_frame as a pattern ("{robot}" replaced by the namespace) or, without "{robot}",
 * "<ns>/<robot_base_frame>" ("<robot_base_frame>" for a robot without namespace). */
std::vector<std::string> readRobotFrames(ros::NodeHandle& pnh, const std::vector<std::string>& robots)
{
  std::vector<std::string> frames;
  XmlRpc::XmlRpcValue raw;
  if (pnh.getParam("robot_base_frames", raw))
  {
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeArray && pnh.getParam("robot_base_frames", frames) &&
        frames.size() == robots.size() &&
        std::none_of(frames.begin(), frames.end(), [](const std::string& f) { return f.empty(); }))
    {
      for (std::string& f : frames)
        while (!f.empty() && f.front() == '/')
          f.erase(0, 1);  // tf2 frame ids have no leading slash
      return frames;
    }
    ROS_WARN("~robot_base_frames must be a list of %zu non-empty frame names (one per robot), got %s; "
             "using ~robot_base_frame",
             robots.size(), describe(raw).c_str());
    frames.clear();
  }
  std::string base = readParam<std::string>(pnh, "robot_base_frame", "base_link", "a frame name");
  if (base.empty())
  {
    ROS_WARN("~robot_base_frame must not be empty; using base_link");
    base = "base_link";
  }
  const std::string key = "{robot}";
  for (const std::string& robot : robots)
  {
    std::string frame = base;
    if (frame.find(key) != std::string::npos)
      for (std::size_t at = frame.find(key); at != std::string::npos; at = frame.find(key, at + robot.size()))
        frame.replace(at, key.size(), robot);
    else if (!robot.empty())
      frame = robot + "/" + base;
    while (!frame.empty() && frame.front() == '/')
      frame.erase(0, 1);
    frames.push_back(frame);
  }
  return frames;
}

FrontierCycleOptions readOptions(ros::NodeHandle& pnh)
{
  FrontierCycleOptions o;
  int threshold = readParam(pnh, "occupied_threshold", kDefaultOccupiedThreshold, "an integer in 1..101");
  if (threshold < 1 || threshold > 101)
  {
    ROS_WARN("~occupied_threshold must be in 1..101, got %d; using %d", threshold, kDefaultOccupiedThreshold);
    threshold = kDefaultOccupiedThreshold;
  }
  o.occupied_threshold = threshold;
  int downsample = readParam(pnh, "distance_downsample", 1, "an integer >= 1");
  if (downsample < 1)
  {
    ROS_WARN("~distance_downsample must be >= 1, got %d; using 1", downsample);
    downsample = 1;
  }
  o.distance_downsample = downsample;
  return o;
}
/// @brief A copy of @p nh whose subscriptions are served by @p queue.
ros::NodeHandle onQueue(ros::NodeHandle nh, ros::CallbackQueue* queue)
{
  nh.setCallbackQueue(queue);
  return nh;
}
}  // namespace

FrontierNode::FrontierNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh)
  , tf_nh_(onQueue(nh, &tf_queue_))
  , tf_listener_(new tf2_ros::TransformListener(tf_buffer_, tf_nh_, false))
  , robots_(readRobots(pnh))
  , options_(readOptions(pnh))
  , cycle_(options_)
{
  tf_thread_ = std::thread([this] {
    while (tf_running_ && tf_nh_.ok())
    {
      try
      {
        tf_queue_.callAvailable(ros::WallDuration(0.01));
      }
      catch (const std::exception& e)
      {
        ROS_ERROR_STREAM_THROTTLE(10.0, "frontier_node: dropped a tf message: " << e.what()
                                  << "; tf listener restarted");
        tf_listener_.reset();
        tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_, tf_nh_, false));
      }
    }
  });
  robot_frames_ = readRobotFrames(pnh, robots_);
  min_frontier_size_m_ = readParam(pnh, "min_frontier_size", 0.5, "a length in metres");
  if (!(min_frontier_size_m_ >= 0.0) || !std::isfinite(min_frontier_size_m_))
  {
    ROS_WARN("~min_frontier_size must be a non-negative length in metres, got %f; using 0.5", min_frontier_size_m_);
    min_frontier_size_m_ = 0.5;
  }
  end_unknown_area_m2_ = readParam(pnh, "end_unknown_area", 1.0, "an area in square metres (inf: off)");
  if (!(end_unknown_area_m2_ >= 0.0))
  {
    ROS_WARN("~end_unknown_area must be a non-negative area in square metres (inf: off), got %f; using 1",
             end_unknown_area_m2_);
    end_unknown_area_m2_ = 1.0;
  }
  footprint_radius_m_ = readParam(pnh, "footprint_radius", 0.18, "a length in metres");
  if (!(footprint_radius_m_ >= 0.0) || !std::isfinite(footprint_radius_m_))
  {
    ROS_WARN("~footprint_radius must be a non-negative length in metres, got %f; using 0.18", footprint_radius_m_);
    footprint_radius_m_ = 0.18;
  }
  view_distance_m_ = readParam(pnh, "view_distance", 2.0, "a length in metres");
  if (!(view_distance_m_ >= 0.0) || !std::isfinite(view_distance_m_))
  {
    ROS_WARN("~view_distance must be a non-negative length in metres, got %f; using 2.0", view_distance_m_);
    view_distance_m_ = 2.0;
  }
  end_view_distance_m_ = readParam(pnh, "end_view_distance", 5.3, "a length in metres");
  if (!(end_view_distance_m_ >= 0.0) || !std::isfinite(end_view_distance_m_))
  {
    ROS_WARN("~end_view_distance must be a non-negative length in metres, got %f; using 5.3", end_view_distance_m_);
    end_view_distance_m_ = 5.3;
  }
  robot_clear_radius_m_ = readParam(pnh, "robot_clear_radius", 0.0, "a length in metres");
  if (!(robot_clear_radius_m_ >= 0.0) || !std::isfinite(robot_clear_radius_m_))
  {
    ROS_WARN("~robot_clear_radius must be a non-negative length in metres, got %f; using 0 (off)",
             robot_clear_radius_m_);
    robot_clear_radius_m_ = 0.0;
  }
  if (robot_clear_radius_m_ > 0.0 && footprint_radius_m_ > 0.0 &&
      robot_clear_radius_m_ >= std::sqrt(2.0) * footprint_radius_m_)
    ROS_WARN("~robot_clear_radius %g m is not below sqrt(2) x ~footprint_radius (%g m): a robot touching a wall "
             "may clear a gap in it wide enough for its disc",
             robot_clear_radius_m_, std::sqrt(2.0) * footprint_radius_m_);
  trail_spacing_m_ = readParam(pnh, "trail_spacing", 0.0, "a length in metres");
  if (!(trail_spacing_m_ >= 0.0) || !std::isfinite(trail_spacing_m_))
  {
    ROS_WARN("~trail_spacing must be a non-negative length in metres, got %f; using 0 (off)", trail_spacing_m_);
    trail_spacing_m_ = 0.0;
  }
  // The paths between maps: a map comes every second or so, a robot drives 0.45 m in that time.
  if (trail_spacing_m_ > 0.0 && robot_clear_radius_m_ > 0.0 && footprint_radius_m_ > 0.0)
  {
    trails_ = std::make_unique<TrailSet>(trail_spacing_m_);
    resetTrails();
    trail_timer_ = nh_.createTimer(ros::Duration(kTrailPeriod), &FrontierNode::trailTimerCallback, this);
  }
  transform_timeout_ = readParam(pnh, "transform_timeout", 0.2, "a time in seconds");
  if (!(transform_timeout_ >= 0.0) || !std::isfinite(transform_timeout_))
  {
    ROS_WARN("~transform_timeout must be a non-negative number of seconds, got %f; using 0.2", transform_timeout_);
    transform_timeout_ = 0.2;
  }
  publish_cells_ = readParam(pnh, "publish_cells", false, "true or false");
  publish_markers_ = readParam(pnh, "publish_markers", true, "true or false");
  frontiers_pub_ = nh_.advertise<coexplore::FrontierArray>("coexplore/frontiers", 1);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("coexplore/frontier_markers", 1);
  map_sub_ = nh_.subscribe("map", 1, &FrontierNode::mapCallback, this);
  // explore_lite's convention: partial updates of the map on <map topic>_updates (a move_base
  // costmap publishes its full grid once and then only the changed window), applied to the
  // last full map.
  update_sub_ = nh_.subscribe(map_sub_.getTopic() + "_updates", 10, &FrontierNode::updateCallback, this);
  std::string names;
  for (std::size_t i = 0; i < robots_.size(); ++i)
    names += (i ? ", " : "") + (robots_[i].empty() ? std::string("''") : robots_[i]) + " (" + robot_frames_[i] + ")";
  ROS_INFO("frontier_node: robots [%s], min_frontier_size %g m (at the end: smaller ones before %g m2 of unknown), "
           "distance_downsample %d, footprint_radius %g m, view_distance %g m (at the end: %g m), "
           "robot_clear_radius %g m, trail_spacing %g m%s",
           names.c_str(), min_frontier_size_m_, end_unknown_area_m2_, options_.distance_downsample,
           footprint_radius_m_, view_distance_m_, end_view_distance_m_, robot_clear_radius_m_, trail_spacing_m_,
           trail_timer_ ? "" : " (trails off)");
}

namespace
{
/** @brief Why @p update cannot be applied to @p map (empty when it can). */
std::string occupancyGridUpdateProblem(const map_msgs::OccupancyGridUpdate& update,
                                       const nav_msgs::OccupancyGrid* map)
{
  std::ostringstream s;
  const std::size_t expected = static_cast<std::size_t>(update.width) * static_cast<std::size_t>(update.height);
  if (map == nullptr)
    s << "no full map received yet to apply it to";
  else if (update.data.size() != expected)
    s << "data has " << update.data.size() << " cells but width x height = " << update.width << " x "
      << update.height << " = " << expected;
  else if (update.x < 0 || update.y < 0 ||
           static_cast<uint64_t>(update.x) + update.width > map->info.width ||
           static_cast<uint64_t>(update.y) + update.height > map->info.height)
    s << "window x " << update.x << ", y " << update.y << ", " << update.width << " x " << update.height
      << " does not lie within the map's " << map->info.width << " x " << map->info.height << " cells";
  else if (!update.header.frame_id.empty() && !map->header.frame_id.empty() &&
           update.header.frame_id != map->header.frame_id)
    s << "frame '" << update.header.frame_id << "' differs from the map's '" << map->header.frame_id << "'";
  return s.str();
}
}  // namespace

void FrontierNode::updateCallback(const map_msgs::OccupancyGridUpdate::ConstPtr& update)
{
  const std::string problem = occupancyGridUpdateProblem(*update, last_map_.get());
  if (!problem.empty())
  {
    ROS_ERROR_THROTTLE(5.0, "frontier_node: dropping map update on topic %s: %s", update_sub_.getTopic().c_str(),
                       problem.c_str());
    return;
  }
  nav_msgs::OccupancyGrid& map = *last_map_;
  const std::size_t width = map.info.width;
  for (std::size_t row = 0; row < update->height; ++row)
    std::copy_n(update->data.begin() + row * update->width, update->width,
                map.data.begin() + (update->y + row) * width + update->x);
  map.header.stamp = update->header.stamp;
  mapCallback(last_map_);
}

FrontierNode::~FrontierNode()
{
  tf_running_ = false;
  if (tf_thread_.joinable())
    tf_thread_.join();
}

bool FrontierNode::lookupRobot(std::size_t index, const std::string& map_frame, const ros::Time& stamp,
                               geometry_msgs::Pose& pose)
{
  const std::string& robot = robots_[index];
  const std::string& frame = robot_frames_[index];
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

void FrontierNode::resetTrails()
{
  trails_->clear();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  trail_samples_.assign(robots_.size(), { nan, nan });
}

void FrontierNode::extendTrail(std::size_t index, double x, double y)
{
  if (!std::isfinite(x) || !std::isfinite(y))
    return;
  std::array<double, 2>& last = trail_samples_[index];
  // NaN (no sample yet) compares false: the first sample is offered
  if (std::hypot(x - last[0], y - last[1]) < trail_spacing_m_)
    return;
  last = { x, y };
  trails_->add(x, y);
}

void FrontierNode::trailTimerCallback(const ros::TimerEvent&)
{
  // The timer is created only with trails_ (the constructor).
  if (trail_frame_.empty())
    return;  // no map yet: its frame is the trails'
  for (std::size_t i = 0; i < robots_.size(); ++i)
  {
    try
    {
      const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(trail_frame_, robot_frames_[i], ros::Time(0));
      extendTrail(i, t.transform.translation.x, t.transform.translation.y);
    }
    catch (const tf2::TransformException&)
    {
      // no pose now: the map callback reports it; the trail waits for the next one
    }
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
  if (map != last_map_)
    last_map_ = boost::make_shared<nav_msgs::OccupancyGrid>(*map);  // what updates apply to
  const GridView grid = gridView(*map);
  if (map->header.frame_id != trail_frame_)
  {
    trail_frame_ = map->header.frame_id;  // points in another frame would be somewhere else
    if (trails_)
      resetTrails();
  }
  const double res = map->info.resolution;
  // Capped at the number of cells: a tiny resolution (or a huge ~min_frontier_size) would
  // otherwise overflow the conversion to size_t (undefined behaviour).
  const double cells = static_cast<double>(map->data.size());
  options_.min_size = static_cast<std::size_t>(std::min(std::ceil(min_frontier_size_m_ / res - 1e-9), cells + 1.0));
  // As the engine (SimParams.end_unknown_cells); inf is off.
  options_.end_open_unknown =
      std::isinf(end_unknown_area_m2_)
          ? std::numeric_limits<std::size_t>::max()
          : static_cast<std::size_t>(std::min(std::ceil(end_unknown_area_m2_ / (res * res) - 1e-9), cells + 1.0));
  // In cells, computed as the engine does (coexplore.sim.preparation.footprint_arguments), so a
  // lockstep run is bit-identical.
  options_.footprint_radius = footprint_radius_m_ / res;
  options_.view_distance = view_distance_m_ / res;
  options_.end_view_distance = end_view_distance_m_ / res;
  // v1 (no configuration space) passes any gap: a robot at a wall would clear a way through it
  options_.robot_clear_radius = footprint_radius_m_ > 0.0 ? robot_clear_radius_m_ / res : 0.0;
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
    if (lookupRobot(i, map->header.frame_id, map->header.stamp, pose))
    {
      const Cell c = pointToCell(map->info, pose.position.x, pose.position.y);
      if (!grid.contains(c))
        ROS_ERROR_THROTTLE(5.0, "frontier_node: %s at (%.2f, %.2f) lies outside the map; it gets infinite distances",
                           robots_[i].c_str(), pose.position.x, pose.position.y);
      else if (options_.footprint_radius <= 0.0 && isOccupied(grid.at(c.row, c.col), options_.occupied_threshold))
        ROS_ERROR_THROTTLE(5.0, "frontier_node: %s at (%.2f, %.2f) stands in an occupied cell; it gets infinite "
                                "distances",
                           robots_[i].c_str(), pose.position.x, pose.position.y);
      robot_cells_[i] = c;
      if (trails_)
        extendTrail(i, pose.position.x, pose.position.y);
    }
    out.robot_poses.push_back(pose);
  }

  const std::vector<Cell>* trail = nullptr;
  if (trails_)
  {
    trails_->cells([&](double x, double y) { return pointToCell(map->info, x, y); }, grid.height, grid.width,
                   trail_cells_);
    trail = &trail_cells_;
  }
  cycle_.run(grid, robot_cells_, result_, nullptr, trail);
  if (options_.footprint_radius > 0.0)
    for (std::size_t i = 0; i < robots_.size(); ++i)
    {
      Cell start;
      if (!grid.contains(robot_cells_[i]))
        continue;
      if (!cycle_.configurationSpace().seed(robot_cells_[i], start))
        ROS_ERROR_THROTTLE(5.0, "frontier_node: no cell near %s where a disc of ~footprint_radius %g m fits; it gets "
                                "infinite distances",
                           robots_[i].c_str(), footprint_radius_m_);
      else if (!result_.frontiers.empty())
      {
        // The frontiers kept are reached by some robot: this one's disc is closed in (a mapped
        // obstacle across its only way out, say); the allocator then has no goal for it.
        const std::size_t m = result_.frontiers.size();
        const auto row = result_.distances.begin() + static_cast<std::ptrdiff_t>(i * m);
        if (std::none_of(row, row + static_cast<std::ptrdiff_t>(m), [](double d) { return std::isfinite(d); }))
          ROS_WARN_THROTTLE(10.0, "frontier_node: %s at (%.2f, %.2f) reaches none of the %zu frontiers its team "
                                  "reaches: its disc is closed in on the map",
                            robots_[i].c_str(), out.robot_poses[i].position.x, out.robot_poses[i].position.y, m);
      }
    }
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
