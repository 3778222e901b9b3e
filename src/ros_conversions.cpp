#include "ros_conversions.h"

#include <cmath>
#include <sstream>

#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2/utils.h>

namespace coexplore
{

std::string occupancyGridProblem(const nav_msgs::OccupancyGrid& map)
{
  std::ostringstream s;
  const double res = map.info.resolution;
  const std::size_t expected = static_cast<std::size_t>(map.info.width) * static_cast<std::size_t>(map.info.height);
  if (!std::isfinite(res) || res <= 0.0)
    s << "resolution must be a positive number of metres per cell, got " << res;
  else if (map.data.size() != expected)
    s << "data has " << map.data.size() << " cells but width x height = " << map.info.width << " x "
      << map.info.height << " = " << expected;
  else if (map.info.width > static_cast<uint32_t>(std::numeric_limits<int>::max()) ||
           map.info.height > static_cast<uint32_t>(std::numeric_limits<int>::max()))
    s << "width and height must fit in an int";
  else if (!std::isfinite(map.info.origin.position.x) || !std::isfinite(map.info.origin.position.y))
    s << "origin position must be finite";
  else if (!std::isfinite(map.info.origin.orientation.x) || !std::isfinite(map.info.origin.orientation.y) ||
           !std::isfinite(map.info.origin.orientation.z) || !std::isfinite(map.info.origin.orientation.w))
    s << "origin orientation must be finite";  // else every frontier goal would come out NaN
  return s.str();
}

GridView gridView(const nav_msgs::OccupancyGrid& map)
{
  return GridView(map.data.data(), static_cast<int>(map.info.height), static_cast<int>(map.info.width));
}

namespace
{
tf2::Transform originTransform(const nav_msgs::MapMetaData& info)
{
  const auto& o = info.origin;
  tf2::Quaternion q(o.orientation.x, o.orientation.y, o.orientation.z, o.orientation.w);
  if (q.length2() < 1e-12)
    q = tf2::Quaternion::getIdentity();
  q.normalize();
  return tf2::Transform(q, tf2::Vector3(o.position.x, o.position.y, o.position.z));
}
}  // namespace

geometry_msgs::Point cellToPoint(const nav_msgs::MapMetaData& info, double row, double col)
{
  const tf2::Vector3 local((col + 0.5) * info.resolution, (row + 0.5) * info.resolution, 0.0);
  const tf2::Vector3 p = originTransform(info) * local;
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  out.z = 0.0;
  return out;
}

Cell pointToCell(const nav_msgs::MapMetaData& info, double x, double y)
{
  const tf2::Vector3 local = originTransform(info).inverse() * tf2::Vector3(x, y, 0.0);
  const double c = std::floor(local.x() / info.resolution);
  const double r = std::floor(local.y() / info.resolution);
  const double limit = 1e9;  // keeps far-away points representable; they are outside any grid anyway
  return Cell{ static_cast<int>(std::max(-limit, std::min(limit, r))),
               static_cast<int>(std::max(-limit, std::min(limit, c))) };
}

coexplore::Frontier toMsg(const GridFrontier& f, const nav_msgs::MapMetaData& info, bool with_cells)
{
  coexplore::Frontier msg;
  msg.centroid = cellToPoint(info, f.centroid_row, f.centroid_col);
  msg.goal = cellToPoint(info, f.goal.row, f.goal.col);
  msg.target = cellToPoint(info, f.target.row, f.target.col);
  msg.size = static_cast<uint32_t>(f.size());
  if (with_cells)
  {
    msg.cells.reserve(f.cells.size());
    for (const Cell& c : f.cells)
      msg.cells.push_back(cellToPoint(info, c.row, c.col));
  }
  return msg;
}

visualization_msgs::MarkerArray frontierMarkers(const std::vector<GridFrontier>& frontiers,
                                                const nav_msgs::OccupancyGrid& map)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = map.header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  const double res = map.info.resolution;
  visualization_msgs::Marker cells;
  cells.header = map.header;
  cells.ns = "frontier_cells";
  cells.id = 0;
  cells.type = visualization_msgs::Marker::CUBE_LIST;
  cells.action = visualization_msgs::Marker::ADD;
  cells.pose.orientation.w = 1.0;
  cells.scale.x = cells.scale.y = res;
  cells.scale.z = 0.02;
  cells.color.r = 0.1f;
  cells.color.g = 0.3f;
  cells.color.b = 1.0f;
  cells.color.a = 1.0f;
  for (const GridFrontier& f : frontiers)
    for (const Cell& c : f.cells)
      cells.points.push_back(cellToPoint(map.info, c.row, c.col));
  if (!cells.points.empty())
    out.markers.push_back(cells);

  int id = 0;
  for (const GridFrontier& f : frontiers)
  {
    const geometry_msgs::Point goal = cellToPoint(map.info, f.goal.row, f.goal.col);
    visualization_msgs::Marker sphere;
    sphere.header = map.header;
    sphere.ns = "frontier_goals";
    sphere.id = id;
    sphere.type = visualization_msgs::Marker::SPHERE;
    sphere.action = visualization_msgs::Marker::ADD;
    sphere.pose.position = goal;
    sphere.pose.orientation.w = 1.0;
    // Diameter grows with the square root of the size: 0.15 m for tiny frontiers, ~0.6 m at 400 cells.
    const double d = 0.15 + 0.0225 * std::sqrt(static_cast<double>(f.size()));
    sphere.scale.x = sphere.scale.y = sphere.scale.z = std::min(d, 1.0);
    sphere.color.g = 0.8f;
    sphere.color.r = 0.1f;
    sphere.color.a = 0.45f;
    out.markers.push_back(sphere);

    visualization_msgs::Marker text;
    text.header = map.header;
    text.ns = "frontier_sizes";
    text.id = id;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.action = visualization_msgs::Marker::ADD;
    // Beside the sphere rather than above it: rviz is mostly viewed top-down.
    text.pose.position = goal;
    text.pose.position.x += 0.5 * sphere.scale.x + 0.25;
    text.pose.position.y += 0.5 * sphere.scale.y + 0.15;
    text.pose.position.z = 0.5;
    text.pose.orientation.w = 1.0;
    text.scale.z = 0.45;
    text.color.r = 0.3f;
    text.color.g = 1.0f;
    text.color.b = 0.3f;
    text.color.a = 1.0f;
    text.text = std::to_string(f.size());
    out.markers.push_back(text);
    ++id;
  }
  return out;
}

}  // namespace coexplore
