// Frontier extraction and wavefront distances for Python (coexplore._core).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "bindings_common.h"
#include "coexplore/achievable.h"
#include "coexplore/block_graph.h"
#include "coexplore/configuration_space.h"
#include "coexplore/frontier_cycle.h"
#include "coexplore/frontier_search.h"
#include "coexplore/trail_set.h"
#include "coexplore/wavefront.h"

namespace coexplore
{
namespace
{

/** @p cells as an (N, 2) int32 array of (row, col). */
py::array_t<int32_t> cellArray(const std::vector<Cell>& cells)
{
  py::array_t<int32_t> out({ static_cast<py::ssize_t>(cells.size()), static_cast<py::ssize_t>(2) });
  auto w = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < cells.size(); ++k)
  {
    w(static_cast<py::ssize_t>(k), 0) = cells[k].row;
    w(static_cast<py::ssize_t>(k), 1) = cells[k].col;
  }
  return out;
}

py::tuple frontierToTuple(const GridFrontier& f)
{
  return py::make_tuple(cellArray(f.cells), py::make_tuple(f.centroid_row, f.centroid_col), py::make_tuple(f.goal.row, f.goal.col),
                        py::make_tuple(f.target.row, f.target.col));
}

py::list frontiersToList(const std::vector<GridFrontier>& frontiers)
{
  py::list out;
  for (const GridFrontier& f : frontiers)
    out.append(frontierToTuple(f));
  return out;
}

py::array_t<double> matrix(const std::vector<double>& data, std::size_t rows, std::size_t cols)
{
  py::array_t<double> out({ static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols) });
  std::copy(data.begin(), data.end(), out.mutable_data());
  return out;
}

std::vector<Cell> robotCellsFromArray(const py::array& a)
{
  if (a.ndim() != 2 || a.shape(1) != 2 || (a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw py::value_error("robot_cells must be an integer array of shape (N, 2) holding (row, col) cells");
  py::array_t<long long, py::array::c_style | py::array::forcecast> c(a);
  auto r = c.unchecked<2>();
  std::vector<Cell> cells(static_cast<std::size_t>(r.shape(0)));
  const long long big = std::numeric_limits<int>::max();
  for (py::ssize_t i = 0; i < r.shape(0); ++i)
  {
    // Out-of-grid robots are allowed here (they get an infinite row); clamp to stay in int range.
    const long long row = std::max(-big, std::min(big, r(i, 0)));
    const long long col = std::max(-big, std::min(big, r(i, 1)));
    cells[static_cast<std::size_t>(i)] = Cell{ static_cast<int>(row), static_cast<int>(col) };
  }
  return cells;
}

/** Throws unless @p value is a finite number of cells >= 0, named @p name in the message. */
void checkCells(double value, const char* name)
{
  if (!(value >= 0.0) || !std::isfinite(value))
    throw py::value_error(std::string(name) + " must be a finite number of cells >= 0, got " + std::to_string(value));
}

/** Validated options of a frontier cycle (radii in cells). */
FrontierCycleOptions cycleOptions(std::size_t min_size, int occupied_threshold, int downsample, double footprint_radius,
                                  double view_distance, std::size_t end_open_unknown, double end_view_distance,
                                  double robot_clear_radius = 0.0)
{
  checkThreshold(occupied_threshold);
  if (downsample < 1)
    throw py::value_error("downsample must be an integer >= 1, got " + std::to_string(downsample));
  checkCells(footprint_radius, "footprint_radius");
  checkCells(view_distance, "view_distance");
  checkCells(end_view_distance, "end_view_distance");
  checkCells(robot_clear_radius, "robot_clear_radius");
  FrontierCycleOptions o;
  o.min_size = min_size;
  o.occupied_threshold = occupied_threshold;
  o.distance_downsample = downsample;
  o.footprint_radius = footprint_radius;
  o.view_distance = view_distance;
  o.end_open_unknown = end_open_unknown;
  o.end_view_distance = end_view_distance;
  o.robot_clear_radius = robot_clear_radius;
  return o;
}

/** Builds @p cs on @p grid for a disc of @p radius cells and floods it from @p seeds (each
 * moved to its start cell); returns the start cells, (-1, -1) for a seed without one. */
std::vector<Cell> buildAndFlood(ConfigurationSpace& cs, const GridView& grid, double radius,
                                const std::vector<Cell>& seeds)
{
  cs.build(grid, radius);
  std::vector<Cell> starts, valid;
  for (const Cell& c : seeds)
  {
    Cell out{ -1, -1 };
    cs.seed(c, out);
    starts.push_back(out);
    if (out.row >= 0)
      valid.push_back(out);
  }
  cs.flood(valid);
  return starts;
}

/** The cells of an optional (K, 2) trail array (None: no trail), each inside @p grid. */
std::vector<Cell> trailFromObject(const py::object& trail, const GridView& grid)
{
  return trail.is_none() ? std::vector<Cell>() : cellsFromArray(trail.cast<py::array>(), grid, "trail");
}

/** One run of @p cycle as (frontiers, D); @p inflation: an InflationLayer of the grid or None;
 * @p trail: cells where robots were, or None. */
py::tuple runCycle(FrontierCycle& cycle, const py::array& grid, const py::array& robot_cells, py::object inflation,
                   const py::object& trail)
{
  const GridView g = gridFromArray(grid);
  const std::vector<Cell> robots = robotCellsFromArray(robot_cells);
  const std::vector<Cell> trail_cells = trailFromObject(trail, g);
  const double radius = cycle.options().footprint_radius;
  const InflationLayer* layer = nullptr;
  if (!inflation.is_none() && radius > 0.0)
  {
    layer = &inflation.cast<const InflationLayer&>();
    if (layer->height() != g.height || layer->width() != g.width)
      throw py::value_error("inflation layer shape differs from the grid's");
    if (layer->inscribedRadius() != radius)
      throw py::value_error("the inflation layer's inscribed radius (" + std::to_string(layer->inscribedRadius()) +
                            " cells) differs from footprint_radius (" + std::to_string(radius) + ")");
  }
  FrontierCycleResult result;
  {
    py::gil_scoped_release release;
    cycle.run(g, robots, result, layer, trail.is_none() ? nullptr : &trail_cells);
  }
  return py::make_tuple(frontiersToList(result.frontiers), matrix(result.distances, robots.size(), result.frontiers.size()));
}

}  // namespace

void bindFrontiers(py::module_& m)
{
  m.attr("STRAIGHT_COST") = kStraightCost;
  m.attr("DIAGONAL_COST") = kDiagonalCost;
  m.attr("WAVEFRONT_RELATIVE_ERROR") = kWavefrontRelativeError;

  m.def(
      "find_frontiers",
      [](const py::array& grid, std::size_t min_size, int occupied_threshold) {
        checkThreshold(occupied_threshold);
        const GridView g = gridFromArray(grid);
        std::vector<GridFrontier> fs;
        {
          py::gil_scoped_release release;
          FrontierSearch search(occupied_threshold);
          fs = search.find(g, min_size);
        }
        return frontiersToList(fs);
      },
      py::arg("grid"), py::arg("min_size"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      "Frontiers of an int8 grid as a list of (cells (K,2) int32, (centroid_row, centroid_col), (goal_row, goal_col)).");

  m.def(
      "wavefront_distances",
      [](const py::array& grid, const py::array& sources, const py::array& targets, int occupied_threshold,
         bool unknown_is_traversable, int downsample) {
        checkThreshold(occupied_threshold);
        if (downsample < 1)
          throw py::value_error("downsample must be an integer >= 1, got " + std::to_string(downsample));
        const GridView g = gridFromArray(grid);
        const std::vector<Cell> s = cellsFromArray(sources, g, "sources");
        const std::vector<Cell> t = cellsFromArray(targets, g, "targets");
        std::vector<double> out;
        {
          py::gil_scoped_release release;
          Wavefront wave(TraversalOptions{ occupied_threshold, unknown_is_traversable });
          if (downsample > 1)
          {
            BlockGraph graph(TraversalOptions{ occupied_threshold, unknown_is_traversable });
            graph.update(g, downsample);
            graph.distances(s, t, out);
          }
          else
            wave.distances(g, s, t, out);
        }
        return matrix(out, s.size(), t.size());
      },
      py::arg("grid"), py::arg("sources"), py::arg("targets"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      py::arg("unknown_is_traversable") = false, py::arg("downsample") = 1,
      "(N, M) wavefront distances in cells from each source to each target; inf when unreachable.");

  m.def(
      "distance_field",
      [](const py::array& grid, const py::array& sources, int occupied_threshold, bool unknown_is_traversable) {
        checkThreshold(occupied_threshold);
        const GridView g = gridFromArray(grid);
        const std::vector<Cell> s = cellsFromArray(sources, g, "sources");
        py::array_t<float> out({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
        {
          py::gil_scoped_release release;
          std::vector<float> field;
          Wavefront wave(TraversalOptions{ occupied_threshold, unknown_is_traversable });
          wave.field(g, s, field);
          std::copy(field.begin(), field.end(), out.mutable_data());
        }
        return out;
      },
      py::arg("grid"), py::arg("sources"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      py::arg("unknown_is_traversable") = false,
      "(H, W) float32 distance in cells from the nearest source; inf where unreachable.");

  m.def(
      "frontiers_with_distances",
      [](const py::array& grid, const py::array& robot_cells, std::size_t min_size, int occupied_threshold,
         int downsample, double footprint_radius, double view_distance, py::object inflation,
         std::size_t end_open_unknown, double end_view_distance) {
        FrontierCycle cycle(cycleOptions(min_size, occupied_threshold, downsample, footprint_radius, view_distance,
                                         end_open_unknown, end_view_distance));
        return runCycle(cycle, grid, robot_cells, inflation, py::none());
      },
      py::arg("grid"), py::arg("robot_cells"), py::arg("min_size"),
      py::arg("occupied_threshold") = kDefaultOccupiedThreshold, py::arg("downsample") = 1,
      py::arg("footprint_radius") = 0.0, py::arg("view_distance") = 40.0, py::arg("inflation") = py::none(),
      py::arg("end_open_unknown") = std::numeric_limits<std::size_t>::max(), py::arg("end_view_distance") = 0.0,
      "One planning tick: (frontiers, D) with frontiers no robot reaches dropped; D in cells. "
      "footprint_radius > 0 (cells) works in the configuration space (goals = viewpoints). "
      "end_open_unknown: with no frontier of min_size left, those of any size with this many open unknown cells behind; "
      "end_view_distance (cells, 0 = off): their viewpoints are then sought on every cell, out to this.");

  // A FrontierCycle kept across ticks (the engine's): its buffers are reused.
  py::class_<FrontierCycle>(m, "FrontierCycle")
      .def(py::init([](std::size_t min_size, int occupied_threshold, int downsample, double footprint_radius,
                       double view_distance, std::size_t end_open_unknown, double end_view_distance,
                       double robot_clear_radius) {
             return FrontierCycle(cycleOptions(min_size, occupied_threshold, downsample, footprint_radius,
                                               view_distance, end_open_unknown, end_view_distance,
                                               robot_clear_radius));
           }),
           py::arg("min_size"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold, py::arg("downsample") = 1,
           py::arg("footprint_radius") = 0.0, py::arg("view_distance") = 40.0,
           py::arg("end_open_unknown") = std::numeric_limits<std::size_t>::max(),
           py::arg("end_view_distance") = 0.0, py::arg("robot_clear_radius") = 0.0)
      .def("run", &runCycle, py::arg("grid"), py::arg("robot_cells"), py::arg("inflation") = py::none(),
           py::arg("trail") = py::none(),
           "(frontiers, D) as frontiers_with_distances, with this cycle's options and buffers; trail: (K, 2) cells "
           "where robots were, freed as the robots' own (robot_clear_radius, cells; frontier_node's trails).")
      .def(
          "cleared",
          [](FrontierCycle& cycle, const py::array& grid, const py::array& robot_cells, const py::object& trail) {
            const GridView g = gridFromArray(grid);
            const std::vector<Cell> robots = robotCellsFromArray(robot_cells);
            const std::vector<Cell> trail_cells = trailFromObject(trail, g);
            py::array_t<int8_t> out({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
            {
              py::gil_scoped_release release;
              const GridView view = cycle.clearRobots(g, robots, trail.is_none() ? nullptr : &trail_cells);
              std::copy(view.data, view.data + view.size(), out.mutable_data());
            }
            return out;
          },
          py::arg("grid"), py::arg("robot_cells"), py::arg("trail") = py::none(),
          "The grid run() plans on: occupied cells within robot_clear_radius of the robots and the trail freed.")
      .def(
          "timings",
          [](const FrontierCycle& c) {
            const FrontierCycleTimings& t = c.timings();
            py::dict d;
            d["frontiers"] = t.frontiers;
            d["cspace"] = t.cspace;
            d["coarse"] = t.coarse;
            d["viewpoints"] = t.viewpoints;
            d["distances"] = t.distances;
            d["rest"] = t.rest;
            d["runs"] = t.runs;
            return d;
          },
          "Cumulative CPU seconds per phase of run() (frontiers, cspace, coarse, viewpoints, distances, rest) and "
          "the number of runs: for benchmarks.");

  // frontier_node's trails (~trail_spacing): path points, one per spacing square of the map frame.
  py::class_<TrailSet>(m, "TrailSet")
      .def(py::init<double>(), py::arg("spacing"), "An empty set of squares spacing metres wide.")
      .def("add", &TrailSet::add, py::arg("x"), py::arg("y"),
           "Adds (x, y) unless a kept point lies in its square; returns whether it was kept.")
      .def("clear", &TrailSet::clear)
      .def("__len__", &TrailSet::size)
      .def_property_readonly("spacing", &TrailSet::spacing, "The squares' width (m).")
      .def(
          "points",
          [](const TrailSet& t) {
            py::array_t<double> out({ static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(2) });
            auto w = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < t.size(); ++i)
            {
              w(static_cast<py::ssize_t>(i), 0) = t.points()[i][0];
              w(static_cast<py::ssize_t>(i), 1) = t.points()[i][1];
            }
            return out;
          },
          "The kept points (K, 2), x and y in metres, in the order they came.")
      .def(
          "cells",
          [](TrailSet& t, double resolution, const py::tuple& origin_xy, const py::tuple& rows_cols) {
            if (!(resolution > 0.0) || !std::isfinite(resolution))
              throw py::value_error("resolution must be a finite length > 0 (m per cell), got " +
                                    std::to_string(resolution));
            if (origin_xy.size() != 2 || rows_cols.size() != 2)
              throw py::value_error("origin must be (x, y) in metres and shape (rows, cols)");
            const std::pair<double, double> origin(origin_xy[0].cast<double>(), origin_xy[1].cast<double>());
            const std::pair<int, int> shape(rows_cols[0].cast<int>(), rows_cols[1].cast<int>());
            if (shape.first < 0 || shape.second < 0)
              throw py::value_error("shape must be non-negative (rows, cols)");
            std::vector<Cell> cells;
            t.cells(
                [&](double x, double y) {
                  const double limit = 1e9;
                  const double r = std::floor((y - origin.second) / resolution);
                  const double c = std::floor((x - origin.first) / resolution);
                  return Cell{ static_cast<int>(std::max(-limit, std::min(limit, r))),
                               static_cast<int>(std::max(-limit, std::min(limit, c))) };
                },
                shape.first, shape.second, cells);
            return cellArray(cells);
          },
          py::arg("resolution"), py::arg("origin"), py::arg("shape"),
          "The distinct (row, col) cells of an axis-aligned grid (origin x, y in m; shape rows, cols) that hold a "
          "kept point, in the order of their first point.");

  m.def(
      "configuration_space",
      [](const py::array& grid, double radius, const py::array& seeds, int occupied_threshold) {
        checkThreshold(occupied_threshold);
        checkCells(radius, "radius");
        const GridView g = gridFromArray(grid);
        const std::vector<Cell> s = cellsFromArray(seeds, g, "seeds");
        py::array_t<int8_t> cells({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
        py::array_t<bool> reached({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
        py::list starts;
        {
          ConfigurationSpace cs(occupied_threshold);
          std::vector<Cell> starts_cells;
          {
            py::gil_scoped_release release;
            starts_cells = buildAndFlood(cs, g, radius, s);
            const GridView v = cs.view();
            std::copy(v.data, v.data + v.size(), cells.mutable_data());
            bool* r = reached.mutable_data();
            for (std::size_t i = 0; i < v.size(); ++i)
              r[i] = cs.reachable(i);
          }
          for (const Cell& c : starts_cells)
            starts.append(py::make_tuple(c.row, c.col));
        }
        return py::make_tuple(cells, reached, starts);
      },
      py::arg("grid"), py::arg("radius"), py::arg("seeds"), py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      "(cspace int8 grid with inscribed cells set to 100, reachable bool mask, start cell per seed or (-1, -1)).");

  m.def(
      "viewpoints",
      [](const py::array& grid, double radius, const py::array& seeds, const py::array& targets, double view_distance,
         int occupied_threshold) {
        checkThreshold(occupied_threshold);
        if (!(radius > 0.0) || !std::isfinite(radius))
          throw py::value_error("radius must be a finite number of cells > 0, got " + std::to_string(radius));
        checkCells(view_distance, "view_distance");
        const GridView g = gridFromArray(grid);
        const std::vector<Cell> s = cellsFromArray(seeds, g, "seeds");
        const std::vector<Cell> t = cellsFromArray(targets, g, "targets");
        py::array_t<int64_t> out({ static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(2) });
        {
          py::gil_scoped_release release;
          ConfigurationSpace cs(occupied_threshold);
          buildAndFlood(cs, g, radius, s);
          int64_t* o = out.mutable_data();
          for (std::size_t k = 0; k < t.size(); ++k)
          {
            Cell view{ -1, -1 };
            if (!cs.viewpoint(g, t[k], view_distance, view))
              view = Cell{ -1, -1 };
            o[2 * k] = view.row;
            o[2 * k + 1] = view.col;
          }
        }
        return out;
      },
      py::arg("grid"), py::arg("radius"), py::arg("seeds"), py::arg("targets"), py::arg("view_distance"),
      py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      "(K, 2) viewpoint of each target cell (ConfigurationSpace::viewpoint on the space of a disc of radius "
      "(cells) flooded from seeds), (-1, -1) where it has none within view_distance (cells).");

  m.def(
      "visible_from_reachable",
      [](const py::array& truth, const py::array& starts, double radius, double range, const py::array& candidates,
         int occupied_threshold) {
        checkThreshold(occupied_threshold);
        const GridView g = gridFromArray(truth);
        const std::vector<Cell> s = cellsFromArray(starts, g, "starts");
        if (candidates.ndim() != 2 || candidates.shape(0) != g.height || candidates.shape(1) != g.width)
          throw py::value_error("candidates must be a boolean array of the grid's shape");
        py::array_t<uint8_t, py::array::c_style | py::array::forcecast> cand(candidates);
        std::vector<uint8_t> c(cand.data(), cand.data() + g.size());
        std::vector<uint8_t> out;
        {
          py::gil_scoped_release release;
          visibleFromReachable(g, s, radius, range, c, out, occupied_threshold);
        }
        py::array_t<bool> mask({ static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width) });
        std::copy(out.begin(), out.end(), mask.mutable_data());
        return mask;
      },
      py::arg("truth"), py::arg("starts"), py::arg("radius"), py::arg("range"), py::arg("candidates"),
      py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
      "Bool mask of the candidate cells visible from the poses a disc of radius (cells) reaches from starts.");
}

}  // namespace coexplore
