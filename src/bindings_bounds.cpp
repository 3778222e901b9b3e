// Exploration-time bounds for Python (coexplore._core): lower bounds on path lengths through
// grid regions (coexplore/path_length_bound.h). Thin: checks arguments, converts arrays.
#include <string>
#include <vector>

#include "bindings_common.h"
#include "coexplore/path_length_bound.h"
#include "coexplore/sight_bound.h"

namespace coexplore
{
namespace
{

py::array_t<uint8_t, py::array::c_style | py::array::forcecast> maskOf(const py::array& a, const char* name)
{
  if (a.ndim() != 2)
    throw py::value_error(std::string(name) + " must be a 2-D boolean array of shape (H, W)");
  return py::array_t<uint8_t, py::array::c_style | py::array::forcecast>(a);
}

}  // namespace

void bindBounds(py::module_& m)
{
  py::class_<PathLengthBound>(m, "PathLengthBound",
                              "Proven lower bounds on continuous path lengths through grid regions, block by block "
                              "(see include/coexplore/path_length_bound.h).")
      .def(py::init([](int block_size) {
             if (block_size < 1)
               throw py::value_error("block_size must be an integer >= 1, got " + std::to_string(block_size));
             return new PathLengthBound(block_size);
           }),
           py::arg("block_size") = 16)
      .def(
          "compute",
          [](PathLengthBound& self, const py::array& robot_mask, const py::array& sight_mask,
             const py::array& sources) {
            auto robot = maskOf(robot_mask, "robot_mask");
            auto sight = maskOf(sight_mask, "sight_mask");
            if (robot.shape(0) != sight.shape(0) || robot.shape(1) != sight.shape(1))
              throw py::value_error("robot_mask and sight_mask must have the same shape");
            const int h = static_cast<int>(robot.shape(0)), w = static_cast<int>(robot.shape(1));
            py::array_t<double, py::array::c_style | py::array::forcecast> pts(sources);
            if (pts.ndim() != 2 || pts.shape(1) != 2)
              throw py::value_error("sources must be a float array of shape (N, 2) holding (x, y) in cell units");
            std::vector<SourcePoint> src(static_cast<std::size_t>(pts.shape(0)));
            auto p = pts.unchecked<2>();
            for (py::ssize_t i = 0; i < pts.shape(0); ++i)
              src[static_cast<std::size_t>(i)] = SourcePoint{ p(i, 0), p(i, 1) };
            std::vector<double> robot_out, sight_out;
            try
            {
              py::gil_scoped_release release;
              self.compute(robot.data(), sight.data(), h, w, src, robot_out, sight_out);
            }
            catch (const std::invalid_argument& e)
            {
              throw py::value_error(e.what());
            }
            py::array_t<double> r({ h, w }), s({ h, w });
            std::copy(robot_out.begin(), robot_out.end(), r.mutable_data());
            std::copy(sight_out.begin(), sight_out.end(), s.mutable_data());
            return py::make_tuple(r, s);
          },
          py::arg("robot_mask"), py::arg("sight_mask"), py::arg("sources"),
          "(robot, sight): float64 (H, W) lower bounds (cell units, inf = unreachable) on the length of a "
          "curve from a source point ((x, y) = (column, row) in cell units) to each cell's square, inside "
          "the robot region, resp. inside the robot region and then the sight region.")
      .def_property_readonly("block_size", &PathLengthBound::blockSize)
      .def_property_readonly("last_expanded", &PathLengthBound::lastExpanded);

  m.def(
      "minimum_in_sight",
      [](const py::array& solid_mask, const py::array& value, const py::array& targets, double range,
         double penetration) {
        auto solid = maskOf(solid_mask, "solid");
        py::array_t<double, py::array::c_style | py::array::forcecast> v(value);
        if (v.ndim() != 2 || v.shape(0) != solid.shape(0) || v.shape(1) != solid.shape(1))
          throw py::value_error("value must be a float array of the solid mask's shape");
        py::array_t<long long, py::array::c_style | py::array::forcecast> t(targets);
        if (t.ndim() != 1)
          throw py::value_error("targets must be a 1-D array of flat cell indices");
        const int h = static_cast<int>(solid.shape(0)), w = static_cast<int>(solid.shape(1));
        std::vector<uint32_t> cells(static_cast<std::size_t>(t.shape(0)));
        for (py::ssize_t i = 0; i < t.shape(0); ++i)
        {
          const long long c = t.at(i);
          if (c < 0 || c >= static_cast<long long>(h) * w)
            throw py::value_error("targets[" + std::to_string(i) + "] is not a cell of the grid");
          cells[static_cast<std::size_t>(i)] = static_cast<uint32_t>(c);
        }
        std::vector<double> out;
        try
        {
          py::gil_scoped_release release;
          minimumInSight(solid.data(), v.data(), h, w, cells, range, penetration, out);
        }
        catch (const std::invalid_argument& e)
        {
          throw py::value_error(e.what());
        }
        py::array_t<double> result(static_cast<py::ssize_t>(out.size()));
        std::copy(out.begin(), out.end(), result.mutable_data());
        return result;
      },
      py::arg("solid"), py::arg("value"), py::arg("targets"), py::arg("range"), py::arg("penetration") = 0.0,
      "For each target (flat cell index): the minimum of value over the cells possibly in its line of sight "
      "within range (cells; see include/coexplore/sight_bound.h).");
}

}  // namespace coexplore
