// Shared helpers of the pybind11 module coexplore._core (one translation unit per topic).
#ifndef COEXPLORE_BINDINGS_COMMON_H
#define COEXPLORE_BINDINGS_COMMON_H

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{
namespace py = pybind11;

/** @brief Registers frontier extraction and wavefront functions (bindings_frontiers.cpp). */
void bindFrontiers(py::module_& m);
/** @brief Registers ray casting, scan integration and other simulator hot loops (bindings_sim.cpp). */
void bindSimulation(py::module_& m);
/** @brief Registers the exploration-time bound helpers (bindings_bounds.cpp). */
void bindBounds(py::module_& m);

/**
 * @brief Views a numpy array as an occupancy grid, or raises ValueError saying what was expected.
 * The array must be C-contiguous int8 of shape (H, W); it must outlive the view.
 */
inline GridView gridFromArray(const py::array& a, const char* name = "grid")
{
  if (a.ndim() != 2)
    throw py::value_error(std::string(name) + " must be a 2-D int8 array of shape (H, W), got " +
                          std::to_string(a.ndim()) + " dimensions");
  if (!a.dtype().is(py::dtype::of<int8_t>()))
    throw py::value_error(std::string(name) + " must have dtype int8 (nav_msgs/OccupancyGrid values), got " +
                          std::string(py::str(a.dtype())));
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(std::string(name) + " must be C-contiguous (use numpy.ascontiguousarray)");
  return GridView(static_cast<const int8_t*>(a.data()), static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)));
}

/**
 * @brief Reads an (N, 2) integer array of (row, col) cells, checking that each lies in @p grid.
 */
inline std::vector<Cell> cellsFromArray(const py::array& a, const GridView& grid, const char* name)
{
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(std::string(name) + " must be an integer array of shape (N, 2) holding (row, col) cells");
  if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw py::value_error(std::string(name) + " must hold integers (row, col), got dtype " +
                          std::string(py::str(a.dtype())));
  py::array_t<long long, py::array::c_style | py::array::forcecast> c(a);
  auto r = c.unchecked<2>();
  std::vector<Cell> cells(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i)
  {
    const long long row = r(i, 0), col = r(i, 1);
    if (row < 0 || col < 0 || row >= grid.height || col >= grid.width)
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] = (" + std::to_string(row) + ", " +
                            std::to_string(col) + ") lies outside the grid of shape (" + std::to_string(grid.height) +
                            ", " + std::to_string(grid.width) + ")");
    cells[static_cast<std::size_t>(i)] = Cell{ static_cast<int>(row), static_cast<int>(col) };
  }
  return cells;
}

/** @brief ValueError unless @p occupied_threshold is a grid value threshold in 1..101. */
inline void checkThreshold(int occupied_threshold)
{
  if (occupied_threshold < 1 || occupied_threshold > 101)
    throw py::value_error("occupied_threshold must be in 1..101, got " + std::to_string(occupied_threshold));
}

}  // namespace coexplore

#endif  // COEXPLORE_BINDINGS_COMMON_H
