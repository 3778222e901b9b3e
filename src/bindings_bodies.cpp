// Robots as bodies for Python (coexplore._core): the exact disc-versus-grid collision test and the
// robots' discs in a spatial hash. Thin: checks arguments.
#include <cmath>
#include <string>

#include "bindings_sim.h"
#include "coexplore/bodies.h"
#include "coexplore/collision.h"

namespace coexplore
{
namespace
{

void checkBody(const DiscBodies& bodies, int index)
{
  if (index < 0 || static_cast<std::size_t>(index) >= bodies.size())
    throw py::value_error("body index " + std::to_string(index) + " out of range 0.." +
                          std::to_string(static_cast<long>(bodies.size()) - 1));
}

}  // namespace

void bindBodies(py::module_& m)
{
  py::class_<FootprintChecker>(m, "FootprintChecker",
                               "Exact disc-versus-grid collision test (occupied, unknown and off-grid cells are solid).")
      .def(py::init([](const py::array& grid, double resolution, double origin_x, double origin_y,
                       int occupied_threshold) {
             checkThreshold(occupied_threshold);
             return new FootprintChecker(gridFromArray(grid), geometryOf(resolution, origin_x, origin_y),
                                         occupied_threshold);
           }),
           py::arg("grid"), py::arg("resolution"), py::arg("origin_x") = 0.0, py::arg("origin_y") = 0.0,
           py::arg("occupied_threshold") = kDefaultOccupiedThreshold)
      .def("collides", &FootprintChecker::collides, py::arg("x"), py::arg("y"), py::arg("radius"),
           "True when a disc of radius (m) at (x, y) overlaps a solid cell.");

  py::class_<DiscBodies>(m, "DiscBodies",
                         "The robots as solid discs in a spatial hash: overlap tests, proximity counts, and "
                         "RayCaster.scan's view of them. Positions in metres in the frame of the world grid.")
      .def(py::init([](int height, int width, double resolution, double origin_x, double origin_y,
                       double bucket_size) {
             if (height < 0 || width < 0)
               throw py::value_error("height and width must be >= 0");
             if (!(bucket_size > 0.0) || !std::isfinite(bucket_size))
               throw py::value_error("bucket_size must be a positive number of metres");
             return new DiscBodies(geometryOf(resolution, origin_x, origin_y), height, width, bucket_size);
           }),
           py::arg("height"), py::arg("width"), py::arg("resolution"), py::arg("origin_x") = 0.0,
           py::arg("origin_y") = 0.0, py::arg("bucket_size") = 1.0)
      .def(
          "add",
          [](DiscBodies& self, double x, double y, double radius) {
            if (!(radius >= 0.0) || !std::isfinite(radius) || !std::isfinite(x) || !std::isfinite(y))
              throw py::value_error("add: position must be finite and radius a finite number >= 0");
            return self.add(x, y, radius);
          },
          py::arg("x"), py::arg("y"), py::arg("radius"), "Adds a live disc; returns its index.")
      .def(
          "set_position",
          [](DiscBodies& self, int index, double x, double y) {
            checkBody(self, index);
            if (!std::isfinite(x) || !std::isfinite(y))
              throw py::value_error("set_position: position must be finite");
            self.setPosition(index, x, y);
          },
          py::arg("index"), py::arg("x"), py::arg("y"))
      .def(
          "set_alive",
          [](DiscBodies& self, int index, bool alive) {
            checkBody(self, index);
            self.setAlive(index, alive);
          },
          py::arg("index"), py::arg("alive"), "A dead body stays where it is as an obstacle.")
      .def(
          "first_overlap",
          [](const DiscBodies& self, int index, double x, double y) {
            checkBody(self, index);
            return self.firstOverlap(index, x, y);
          },
          py::arg("index"), py::arg("x"), py::arg("y"),
          "Lowest index of another body that body index at (x, y) would overlap, or -1.")
      .def(
          "overlaps",
          [](const DiscBodies& self, int index, double x, double y) {
            checkBody(self, index);
            return self.overlaps(index, x, y);
          },
          py::arg("index"), py::arg("x"), py::arg("y"),
          "True when body index at (x, y) would overlap another body, live or dead (touching is allowed).")
      .def("count_near", &DiscBodies::countNear, py::arg("distance"),
           "Number of live bodies with another live body whose centre lies within distance (m).")
      .def(
          "position",
          [](const DiscBodies& self, int index) {
            checkBody(self, index);
            return py::make_tuple(self.x(index), self.y(index));
          },
          py::arg("index"))
      .def("__len__", &DiscBodies::size);
}

}  // namespace coexplore
