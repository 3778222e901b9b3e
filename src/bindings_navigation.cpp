// Navigation for Python (coexplore._core): the costmap classes, the inflation layer and A* planning.
// Thin: checks arguments, converts arrays.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings_sim.h"

namespace coexplore
{

void bindInflationLayer(py::module_& m)
{
  m.attr("COST_FREE") = kCostFree;
  m.attr("COST_INFLATED") = kCostInflated;
  m.attr("COST_INSCRIBED") = kCostInscribed;
  m.attr("COST_LETHAL") = kCostLethal;
  m.attr("COST_UNKNOWN") = kCostUnknown;

  py::class_<InflationLayer>(m, "InflationLayer",
                             "Per-cell inflation level (0 none, 1 inflated, 2 inscribed) around occupied cells.")
      .def(py::init([](int height, int width, double inscribed_radius, double inflation_radius, bool clearable) {
             if (height < 0 || width < 0)
               throw py::value_error("height and width must be >= 0");
             if (!(inscribed_radius >= 0.0) || !(inflation_radius >= inscribed_radius) || !std::isfinite(inflation_radius))
               throw py::value_error("inflation radii (cells) must satisfy 0 <= inscribed_radius <= inflation_radius, got " +
                                     std::to_string(inscribed_radius) + ", " + std::to_string(inflation_radius));
             try
             {
               return new InflationLayer(height, width, inscribed_radius, inflation_radius, clearable);
             }
             catch (const std::invalid_argument& e)
             {
               throw py::value_error(e.what());
             }
           }),
           py::arg("height"), py::arg("width"), py::arg("inscribed_radius"), py::arg("inflation_radius"),
           py::arg("clearable") = false,
           "clearable: keep per-cell stamp counts so that cells that stop being occupied can be unstamped.")
      .def_property_readonly("clearable", &InflationLayer::clearable)
      .def(
          "unstamp",
          [](InflationLayer& self, int row, int col) {
            if (row < 0 || col < 0 || row >= self.height() || col >= self.width())
              throw py::value_error("cell outside the layer");
            if (!self.clearable())
              throw py::value_error("unstamp needs a layer built with clearable=True");
            try
            {
              self.unstamp(static_cast<std::size_t>(row) * static_cast<std::size_t>(self.width()) +
                           static_cast<std::size_t>(col));
            }
            catch (const std::logic_error& e)
            {
              throw py::value_error(e.what());
            }
          },
          py::arg("row"), py::arg("col"), "Takes back the stamp of a cell that is no longer occupied.")
      .def(
          "rebuild",
          [](InflationLayer& self, const py::array& map, int occupied_threshold) {
            checkThreshold(occupied_threshold);
            const GridView g = gridFromArray(map, "map");
            checkShape(self, g.height, g.width);
            py::gil_scoped_release release;
            self.rebuild(g, occupied_threshold);
          },
          py::arg("map"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
          "Clears the layer and stamps every occupied cell of map.")
      .def(
          "stamp",
          [](InflationLayer& self, int row, int col) {
            if (row < 0 || col < 0 || row >= self.height() || col >= self.width())
              throw py::value_error("cell outside the layer");
            self.stamp(static_cast<std::size_t>(row) * static_cast<std::size_t>(self.width()) + static_cast<std::size_t>(col));
          },
          py::arg("row"), py::arg("col"), "Stamps the inflation disc of one occupied cell.")
      .def_property_readonly(
          "levels",
          [](py::object self_obj) {
            InflationLayer& self = self_obj.cast<InflationLayer&>();
            return py::array_t<uint8_t>({ static_cast<py::ssize_t>(self.height()), static_cast<py::ssize_t>(self.width()) },
                                        self.data(), self_obj);
          },
          "(H, W) uint8 view of the levels (valid while the layer lives).")
      .def(
          "costmap",
          [](const InflationLayer& self, const py::array& map, int occupied_threshold) {
            const GridView g = gridFromArray(map, "map");
            checkShape(self, g.height, g.width);
            py::array_t<uint8_t> out({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
            self.costmap(g, occupied_threshold, out.mutable_data());
            return out;
          },
          py::arg("map"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
          "(H, W) uint8 costmap classes of map with this layer: COST_FREE, COST_INFLATED, COST_INSCRIBED, "
          "COST_LETHAL, COST_UNKNOWN.")
      .def_property_readonly("inscribed_radius", &InflationLayer::inscribedRadius)
      .def_property_readonly("inflation_radius", &InflationLayer::inflationRadius);
}

void bindPathPlanner(py::module_& m)
{
  py::class_<PathPlanner>(m, "PathPlanner", "A* on a map with an InflationLayer to the passable cells near a goal point.")
      .def(py::init([](int inflated_cost_factor, double escape_radius, int occupied_threshold,
                       int unknown_cost_factor) {
             checkThreshold(occupied_threshold);
             if (inflated_cost_factor < 1)
               throw py::value_error("inflated_cost_factor must be >= 1");
             if (!(escape_radius >= 0.0) || !std::isfinite(escape_radius))
               throw py::value_error("escape_radius must be a finite number of cells >= 0");
             if (unknown_cost_factor < 0)
               throw py::value_error("unknown_cost_factor must be >= 0 (0: unknown cells are impassable)");
             return new PathPlanner(
                 PlannerOptions{ inflated_cost_factor, escape_radius, occupied_threshold, unknown_cost_factor });
           }),
           py::arg("inflated_cost_factor") = 3, py::arg("escape_radius") = 6.0,
           py::arg("occupied_threshold") = kDefaultOccupiedThreshold, py::arg("unknown_cost_factor") = 0)
      .def(
          "plan",
          [](PathPlanner& self, const py::array& map, const InflationLayer& inflation, int start_row, int start_col,
             double goal_row, double goal_col, double tolerance, py::object obstacles,
             double max_cost) -> py::object {
            const GridView g = gridFromArray(map, "map");
            checkShape(inflation, g.height, g.width);
            if (!std::isfinite(goal_row) || !std::isfinite(goal_col) || !(tolerance >= 0.0))
              throw py::value_error("goal must be finite and tolerance >= 0");
            if (!(max_cost >= 0.0))
              throw py::value_error("max_cost must be >= 0 (inf: no bound)");
            std::vector<DiscObstacle> discs;
            if (!obstacles.is_none())
            {
              py::array_t<double, py::array::c_style | py::array::forcecast> a(obstacles);
              if (a.ndim() != 2 || (a.shape(0) > 0 && a.shape(1) != 3 && a.shape(1) != 4))
                throw py::value_error(
                    "obstacles must be an (K, 3) or (K, 4) array of (row, col, radius[, mask_radius]) in cells");
              for (py::ssize_t k = 0; k < a.shape(0); ++k)
              {
                const DiscObstacle d{ a.at(k, 0), a.at(k, 1), a.at(k, 2), a.shape(1) == 4 ? a.at(k, 3) : 0.0 };
                if (!std::isfinite(d.row) || !std::isfinite(d.col) || !std::isfinite(d.radius) ||
                    !std::isfinite(d.mask_radius) || d.radius < 0.0 || d.mask_radius < 0.0)
                  throw py::value_error("obstacles[" + std::to_string(k) +
                                        "] must be finite (row, col, radius[, mask_radius]) with radii >= 0");
                discs.push_back(d);
              }
            }
            std::vector<Cell> path;
            bool found;
            {
              py::gil_scoped_release release;
              found = self.plan(g, inflation, Cell{ start_row, start_col }, goal_row, goal_col, tolerance, path, discs,
                                max_cost);
            }
            if (!found)
              return py::none();
            py::array_t<int32_t> out({ static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(2) });
            auto w = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < path.size(); ++k)
            {
              w(static_cast<py::ssize_t>(k), 0) = path[k].row;
              w(static_cast<py::ssize_t>(k), 1) = path[k].col;
            }
            return std::move(out);
          },
          py::arg("map"), py::arg("inflation"), py::arg("start_row"), py::arg("start_col"), py::arg("goal_row"),
          py::arg("goal_col"), py::arg("tolerance"), py::arg("obstacles") = py::none(),
          py::arg("max_cost") = std::numeric_limits<double>::infinity(),
          "Path as (K, 2) int32 (row, col) cells from the start to a goal cell, or None when no goal cell is "
          "reachable. Goal point and tolerance are in (continuous) cell units. obstacles: optional (K, 3) or "
          "(K, 4) (row, col, radius[, mask_radius]) robot discs in cells for this plan only: cells whose centre "
          "lies within radius are blocked, occupied cells whose square comes within mask_radius count as free "
          "(see DiscObstacle); max_cost: None is returned when every path costs more than this many straight "
          "steps (the search stops there too).")
      .def(
          "passable",
          [](const PathPlanner& self, const py::array& map, const InflationLayer& inflation, int row, int col) {
            const GridView g = gridFromArray(map, "map");
            checkShape(inflation, g.height, g.width);
            return g.contains(row, col) && self.passable(g, inflation, g.index(row, col));
          },
          py::arg("map"), py::arg("inflation"), py::arg("row"), py::arg("col"),
          "True when a robot's centre may be planned through cell (row, col).")
      .def_property_readonly("last_expanded", &PathPlanner::lastExpanded)
      .def_property_readonly("last_cost", &PathPlanner::lastCost,
                             "Cost of the last plan's path in straight steps (inf after a failure).");
}

}  // namespace coexplore
