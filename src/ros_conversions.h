// Conversions between ROS messages and the ROS-free core (the only place that knows both).
#ifndef COEXPLORE_ROS_CONVERSIONS_H
#define COEXPLORE_ROS_CONVERSIONS_H

#include <string>
#include <vector>

#include <coexplore/FrontierArray.h>
#include <geometry_msgs/Point.h>
#include <nav_msgs/OccupancyGrid.h>
#include <visualization_msgs/MarkerArray.h>

#include "coexplore/frontier_search.h"
#include "coexplore/grid.h"

namespace coexplore
{

/** @brief Empty when @p map is usable, else a sentence saying what is wrong with it. */
std::string occupancyGridProblem(const nav_msgs::OccupancyGrid& map);

/** @brief View of the map's data (the message must outlive the view). */
GridView gridView(const nav_msgs::OccupancyGrid& map);

/** @brief Centre of grid position (row, col) (fractional allowed) in the map's frame. */
geometry_msgs::Point cellToPoint(const nav_msgs::MapMetaData& info, double row, double col);

/** @brief The cell containing (x, y) of the map's frame (may lie outside the grid). */
Cell pointToCell(const nav_msgs::MapMetaData& info, double x, double y);

/** @brief Fills a Frontier message; cells only when @p with_cells. */
coexplore::Frontier toMsg(const GridFrontier& f, const nav_msgs::MapMetaData& info, bool with_cells);

/**
 * @brief Frontier markers: all frontier cells as blue cubes, each frontier's size as green text
 * above a green sphere at its goal whose diameter grows with the size.
 */
visualization_msgs::MarkerArray frontierMarkers(const std::vector<GridFrontier>& frontiers,
                                                const nav_msgs::OccupancyGrid& map);

}  // namespace coexplore

#endif  // COEXPLORE_ROS_CONVERSIONS_H
