// The 2D lidar for Python (coexplore._core): ray casting against the ground truth and the robots'
// discs. Thin: checks arguments, converts arrays.
#include <algorithm>
#include <string>
#include <vector>

#include "bindings_sim.h"
#include "coexplore/bodies.h"

namespace coexplore
{
namespace
{

/** RayCaster bound together with its lidar configuration. */
struct PyRayCaster
{
  RayCaster caster;
  LidarConfig config;
  std::vector<double> buffer;
  std::vector<int32_t> sources;
};

}  // namespace

void bindRayCaster(py::module_& m)
{
  py::class_<PyRayCaster>(m, "RayCaster",
                          "2D lidar ray casting against a ground-truth grid (occupied and unknown cells are solid).")
      .def(py::init([](const py::array& grid, double resolution, double origin_x, double origin_y, int beam_count,
                       double fov, double range_min, double range_max, int occupied_threshold, bool edge_is_wall) {
             checkThreshold(occupied_threshold);
             const GridView g = gridFromArray(grid);
             return new PyRayCaster{ RayCaster(g, geometryOf(resolution, origin_x, origin_y), occupied_threshold,
                                               edge_is_wall),
                                     lidarOf(beam_count, fov, range_min, range_max),
                                     {},
                                     {} };
           }),
           py::arg("grid"), py::arg("resolution"), py::arg("origin_x") = 0.0, py::arg("origin_y") = 0.0,
           py::arg("beam_count") = 683, py::arg("fov") = kDefaultFov, py::arg("range_min") = 0.03,
           py::arg("range_max") = 10.6, py::arg("occupied_threshold") = kDefaultOccupiedThreshold,
           py::arg("edge_is_wall") = false)
      .def(
          "scan",
          [](PyRayCaster& self, double x, double y, double yaw, const DiscBodies* bodies, int exclude) {
            if (bodies != nullptr && (exclude < -1 || exclude >= static_cast<int>(bodies->size())))
              throw py::value_error("exclude must be -1 or a body index, got " + std::to_string(exclude));
            {
              py::gil_scoped_release release;
              self.caster.scan(x, y, yaw, self.config, self.buffer, bodies, exclude);
            }
            py::array_t<double> out(static_cast<py::ssize_t>(self.buffer.size()));
            std::copy(self.buffer.begin(), self.buffer.end(), out.mutable_data());
            return out;
          },
          py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("bodies") = nullptr, py::arg("exclude") = -1,
          "Ranges (float64, metres) of one scan from (x, y, yaw); range_max where a beam has no return. "
          "With bodies (a DiscBodies), the discs of all bodies but exclude (the sensor's own) are seen too. "
          "Integrate these (exact); a sensor_msgs/LaserScan takes them as float32.")
      .def(
          "scan_with_sources",
          [](PyRayCaster& self, double x, double y, double yaw, const DiscBodies& bodies, int exclude) {
            if (exclude < -1 || exclude >= static_cast<int>(bodies.size()))
              throw py::value_error("exclude must be -1 or a body index, got " + std::to_string(exclude));
            {
              py::gil_scoped_release release;
              self.caster.scan(x, y, yaw, self.config, self.buffer, &bodies, exclude, &self.sources);
            }
            py::array_t<double> out(static_cast<py::ssize_t>(self.buffer.size()));
            std::copy(self.buffer.begin(), self.buffer.end(), out.mutable_data());
            py::array_t<int32_t> sources(static_cast<py::ssize_t>(self.sources.size()));
            std::copy(self.sources.begin(), self.sources.end(), sources.mutable_data());
            return py::make_tuple(out, sources);
          },
          py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("bodies"), py::arg("exclude") = -1,
          "(ranges, sources): scan(x, y, yaw, bodies, exclude), and per beam (int32) the index of the body whose "
          "disc returned it, -1 where the grid did or nothing did.")
      .def_property_readonly("edge_is_wall", [](const PyRayCaster& self) { return self.caster.edgeIsWall(); })
      .def(
          "cast_beam",
          [](const PyRayCaster& self, double x, double y, double angle, double max_range) {
            return self.caster.castBeam(x, y, angle, max_range);
          },
          py::arg("x"), py::arg("y"), py::arg("angle"), py::arg("max_range"),
          "Distance (m) along a map-frame angle to the first solid cell; max_range without a hit.")
      .def_property_readonly("beam_count", [](const PyRayCaster& self) { return self.config.beam_count; })
      .def_property_readonly("fov", [](const PyRayCaster& self) { return self.config.fov; })
      .def_property_readonly("range_min", [](const PyRayCaster& self) { return self.config.range_min; })
      .def_property_readonly("range_max", [](const PyRayCaster& self) { return self.config.range_max; })
      .def_property_readonly("angle_min", [](const PyRayCaster& self) { return self.config.angleMin(); })
      .def_property_readonly("angle_increment", [](const PyRayCaster& self) { return self.config.angleIncrement(); });
}

}  // namespace coexplore
