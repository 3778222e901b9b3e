// Shared helpers and the registration functions of the simulator's bindings (coexplore._core):
// one file per bound class family, registered by bindSimulation (bindings_sim.cpp) in a fixed order.
#ifndef COEXPLORE_BINDINGS_SIM_H
#define COEXPLORE_BINDINGS_SIM_H

#include <cmath>
#include <stdexcept>
#include <string>

#include "bindings_common.h"
#include "coexplore/path_planner.h"
#include "coexplore/ray_casting.h"
#include "coexplore/scan_integration.h"

namespace coexplore
{
/** @brief Registers LOG_ODDS_SCALE, count_known, LogOddsModel and MapMerge (bindings_mapping.cpp). */
void bindMapModels(py::module_& m);
/** @brief Registers ScanIntegrator, mapping with known poses (bindings_mapping.cpp). */
void bindScanIntegrator(py::module_& m);
/** @brief Registers RayCaster, the 2D lidar (bindings_lidar.cpp). */
void bindRayCaster(py::module_& m);
/** @brief Registers the COST_* classes and InflationLayer (bindings_navigation.cpp). */
void bindInflationLayer(py::module_& m);
/** @brief Registers PathPlanner, A* on a map with an inflation layer (bindings_navigation.cpp). */
void bindPathPlanner(py::module_& m);
/** @brief Registers FootprintChecker and DiscBodies, robots as solid discs (bindings_bodies.cpp). */
void bindBodies(py::module_& m);

/** @brief The lidar's default field of view (240 degrees), in radians. */
constexpr double kDefaultFov = 240.0 * M_PI / 180.0;

/** @brief A grid geometry, or ValueError when the resolution or origin is not finite and positive. */
inline GridGeometry geometryOf(double resolution, double origin_x, double origin_y)
{
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw py::value_error("resolution must be a positive number of metres per cell, got " + std::to_string(resolution));
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y))
    throw py::value_error("origin must be finite");
  return GridGeometry{ resolution, origin_x, origin_y };
}

/** @brief A validated lidar configuration, or ValueError saying what is wrong. */
inline LidarConfig lidarOf(int beam_count, double fov, double range_min, double range_max)
{
  LidarConfig config{ beam_count, fov, range_min, range_max };
  try
  {
    config.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw py::value_error(e.what());
  }
  return config;
}

/** @brief A writeable occupancy grid view of @p a (see gridFromArray), or ValueError naming it. */
inline MutableGridView mutableGridFromArray(py::array& a, const char* name)
{
  const GridView v = gridFromArray(a, name);
  if (!a.writeable())
    throw py::value_error(std::string(name) + " must be writeable");
  return MutableGridView{ static_cast<int8_t*>(a.mutable_data()), v.height, v.width };
}

/** @brief ValueError unless @p layer has the shape (@p height, @p width) of the map it is used with. */
inline void checkShape(const InflationLayer& layer, int height, int width)
{
  if (layer.height() != height || layer.width() != width)
    throw py::value_error("map of shape (" + std::to_string(height) + ", " + std::to_string(width) +
                          ") does not match the inflation layer of shape (" + std::to_string(layer.height()) + ", " +
                          std::to_string(layer.width()) + ")");
}

}  // namespace coexplore

#endif  // COEXPLORE_BINDINGS_SIM_H
