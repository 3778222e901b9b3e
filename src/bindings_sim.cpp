// Simulator hot loops for Python (coexplore._core): lidar ray casting, scan integration,
// footprint collision, robot bodies, costmaps and A* planning. Thin: checks arguments, converts arrays.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bindings_common.h"
#include "coexplore/bodies.h"
#include "coexplore/collision.h"
#include "coexplore/map_merge.h"
#include "coexplore/path_planner.h"
#include "coexplore/ray_casting.h"
#include "coexplore/scan_integration.h"

namespace coexplore
{
namespace
{

GridGeometry geometryOf(double resolution, double origin_x, double origin_y)
{
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw py::value_error("resolution must be a positive number of metres per cell, got " + std::to_string(resolution));
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y))
    throw py::value_error("origin must be finite");
  return GridGeometry{ resolution, origin_x, origin_y };
}

LidarConfig lidarOf(int beam_count, double fov, double range_min, double range_max)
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

void checkThreshold(int occupied_threshold)
{
  if (occupied_threshold < 1 || occupied_threshold > 101)
    throw py::value_error("occupied_threshold must be in 1..101, got " + std::to_string(occupied_threshold));
}

MutableGridView mutableGridFromArray(py::array& a, const char* name)
{
  const GridView v = gridFromArray(a, name);
  if (!a.writeable())
    throw py::value_error(std::string(name) + " must be writeable");
  return MutableGridView{ static_cast<int8_t*>(a.mutable_data()), v.height, v.width };
}

/** RayCaster bound together with its lidar configuration. */
struct PyRayCaster
{
  RayCaster caster;
  LidarConfig config;
  std::vector<double> buffer;
  std::vector<int32_t> sources;
};

constexpr double kDefaultFov = 240.0 * M_PI / 180.0;

/** ScanIntegrator with reusable lists of changed cells. */
struct PyScanIntegrator
{
  ScanIntegrator integrator;
  std::vector<uint32_t> changed;
  std::vector<uint32_t> newly_occupied;
  std::vector<CellChange> changes;         ///< log-odds: the robot (or shared) map's changes
  std::vector<CellChange> merged_changes;  ///< log-odds: the team map's changes
};

LogOddsGridView logOddsFromArray(py::array& a, const MutableGridView& map)
{
  if (a.ndim() != 2 || !a.dtype().is(py::dtype::of<int16_t>()) || !(a.flags() & py::array::c_style) || !a.writeable())
    throw py::value_error("log_odds must be a writeable C-contiguous int16 array of shape (H, W)");
  if (a.shape(0) != map.height || a.shape(1) != map.width)
    throw py::value_error("log_odds must have the shape of map");
  return LogOddsGridView{ static_cast<int16_t*>(a.mutable_data()), map.height, map.width };
}

int fixedLogOdds(double value, const char* name)
{
  const double scaled = std::round(value * kLogOddsScale);
  if (!std::isfinite(value) || std::abs(scaled) > 32767.0)
    throw py::value_error(std::string("log-odds model: ") + name + " must be a finite log-odds within +-32.767, got " +
                          std::to_string(value));
  return static_cast<int>(scaled);
}

void checkShape(const InflationLayer& layer, int height, int width)
{
  if (layer.height() != height || layer.width() != width)
    throw py::value_error("map of shape (" + std::to_string(height) + ", " + std::to_string(width) +
                          ") does not match the inflation layer of shape (" + std::to_string(layer.height()) + ", " +
                          std::to_string(layer.width()) + ")");
}

/** Checks a scan's ranges against the integrator's lidar; returns the beam count. */
int checkRanges(const PyScanIntegrator& self, const py::array& ranges)
{
  if (ranges.ndim() != 1)
    throw py::value_error("ranges must be a 1-D array of beam_count readings in metres");
  const int beams = self.integrator.config().beam_count;
  if (static_cast<int>(ranges.shape(0)) != beams)
    throw py::value_error("ranges has " + std::to_string(ranges.shape(0)) + " readings, the lidar has " +
                          std::to_string(beams) + " beams");
  return beams;
}

/** Optional merged map and inflation layer an integration also updates. */
struct MergeTargets
{
  bool has_merged = false;
  MutableGridView merged;
  InflationLayer* inflation = nullptr;
};

MergeTargets mergeTargets(const MutableGridView& map, py::object merged, py::object inflation)
{
  MergeTargets t;
  if (!merged.is_none())
  {
    py::array arr = merged.cast<py::array>();
    t.merged = mutableGridFromArray(arr, "merged");
    if (t.merged.height != map.height || t.merged.width != map.width)
      throw py::value_error("merged must have the shape of map");
    if (t.merged.data == map.data)
      t.has_merged = false;  // integrating straight into the merged map
    else
      t.has_merged = true;
  }
  if (!inflation.is_none())
  {
    t.inflation = &inflation.cast<InflationLayer&>();
    checkShape(*t.inflation, map.height, map.width);
  }
  return t;
}

void applyChanges(PyScanIntegrator& self, const MutableGridView& map, const MergeTargets& t)
{
  if (t.has_merged)
  {
    self.newly_occupied.clear();
    mergeCells(map.data, t.merged, self.changed, t.inflation ? &self.newly_occupied : nullptr);
    if (t.inflation)
      for (uint32_t i : self.newly_occupied)
        t.inflation->stamp(i);
  }
  else if (t.inflation)
  {
    for (uint32_t i : self.changed)
      if (map.data[i] == kMapOccupied)
        t.inflation->stamp(i);
  }
}

void checkBody(const DiscBodies& bodies, int index)
{
  if (index < 0 || static_cast<std::size_t>(index) >= bodies.size())
    throw py::value_error("body index " + std::to_string(index) + " out of range 0.." +
                          std::to_string(static_cast<long>(bodies.size()) - 1));
}

/** Where the changes of a log-odds integration go besides the map itself. */
struct LogOddsTargets
{
  MapMerge* merge = nullptr;
  MutableGridView merged;
  InflationLayer* inflation = nullptr;
  uint8_t* known = nullptr;
};

LogOddsTargets logOddsTargets(const MutableGridView& map, py::object merge, py::object merged, py::object inflation,
                              py::object known)
{
  LogOddsTargets t;
  if (merge.is_none() != merged.is_none())
    throw py::value_error("merge (a MapMerge) and merged (the team map it keeps) go together");
  if (!merge.is_none())
  {
    t.merge = &merge.cast<MapMerge&>();
    py::array arr = merged.cast<py::array>();
    t.merged = mutableGridFromArray(arr, "merged");
    if (t.merged.height != map.height || t.merged.width != map.width || t.merge->height() != map.height ||
        t.merge->width() != map.width)
      throw py::value_error("merge and merged must have the shape of map");
    if (t.merged.data == map.data)
      throw py::value_error("merged must not be map itself (without a merge, map is the team map)");
  }
  if (!inflation.is_none())
  {
    t.inflation = &inflation.cast<InflationLayer&>();
    checkShape(*t.inflation, map.height, map.width);
  }
  if (!known.is_none())
  {
    py::array arr = known.cast<py::array>();
    if (arr.ndim() != 2 || arr.itemsize() != 1 || !(arr.flags() & py::array::c_style) || !arr.writeable() ||
        arr.shape(0) != map.height || arr.shape(1) != map.width)
      throw py::value_error("known must be a writeable C-contiguous bool or uint8 array of the map's shape");
    t.known = static_cast<uint8_t*>(arr.mutable_data());
  }
  return t;
}

/** Carries a robot map's changes into the team map, its inflation layer and its ever-known mask. */
void applyLogOddsChanges(PyScanIntegrator& self, const LogOddsTargets& t)
{
  const std::vector<CellChange>* team = &self.changes;
  if (t.merge)
  {
    self.merged_changes.clear();
    t.merge->apply(self.changes, t.merged, &self.merged_changes);
    team = &self.merged_changes;
  }
  if (t.inflation)
    t.inflation->apply(*team);
  if (t.known)
    markKnown(*team, t.known);
}

/** A C-contiguous 2-D array of @p dtype_name's bytes, or ValueError naming @p name. */
const uint8_t* byteGrid(const py::array& a, const char* name, bool allow_int8, bool allow_bool)
{
  const bool is_int8 = a.dtype().is(py::dtype::of<int8_t>()), is_bool = a.dtype().is(py::dtype::of<bool>());
  if (a.ndim() != 2 || !((allow_int8 && is_int8) || (allow_bool && is_bool)))
    throw py::value_error(std::string(name) + " must be a 2-D " +
                          (allow_int8 && allow_bool ? "int8 or bool" : (allow_bool ? "bool" : "int8")) +
                          " array, got " + std::to_string(a.ndim()) + " dimensions of " + std::string(py::str(a.dtype())));
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(std::string(name) + " must be C-contiguous (use numpy.ascontiguousarray)");
  return static_cast<const uint8_t*>(a.data());
}

/** Cells of @p values (int8: known, >= 0; bool: true) where @p mask is true (all without one). */
/** Sum of @p bit(i) (0 or 1) over i < n, in blocks whose 16-bit partial sums cannot overflow. */
template <class Bit>
std::size_t blockSum(std::size_t n, Bit bit)
{
  constexpr std::size_t kBlock = 65535;
  std::size_t count = 0;
  for (std::size_t begin = 0; begin < n; begin += kBlock)
  {
    const std::size_t end = std::min(n, begin + kBlock);
    uint16_t partial = 0;
    for (std::size_t i = begin; i < end; ++i)
      partial = static_cast<uint16_t>(partial + bit(i));
    count += partial;
  }
  return count;
}

std::size_t countKnown(const py::array& values, const py::object& mask_obj)
{
  const uint8_t* v = byteGrid(values, "values", true, true);
  const bool is_int8 = values.dtype().is(py::dtype::of<int8_t>());
  const std::size_t n = static_cast<std::size_t>(values.size());
  const uint8_t* m = nullptr;
  py::array mask;
  if (!mask_obj.is_none())
  {
    mask = mask_obj.cast<py::array>();
    m = byteGrid(mask, "mask", false, true);
    if (mask.shape(0) != values.shape(0) || mask.shape(1) != values.shape(1))
      throw py::value_error("mask of shape (" + std::to_string(mask.shape(0)) + ", " + std::to_string(mask.shape(1)) +
                            ") does not match values of shape (" + std::to_string(values.shape(0)) + ", " +
                            std::to_string(values.shape(1)) + ")");
  }
  py::gil_scoped_release release;
  // Branch-free byte loops that vectorise: int8 known = sign bit clear (bytes read unsigned);
  // bool = 0 / 1. Each block of at most 65535 cells sums into 16 bits: a 64-bit sum per byte
  // would widen every lane eight times (twice as slow on the 2.5 M-cell building).
  if (is_int8 && m)
    return blockSum(n, [v, m](std::size_t i) { return static_cast<uint8_t>(((v[i] >> 7) ^ 1) & m[i]); });
  if (is_int8)
    return blockSum(n, [v](std::size_t i) { return static_cast<uint8_t>((v[i] >> 7) ^ 1); });
  if (m)
    return blockSum(n, [v, m](std::size_t i) { return static_cast<uint8_t>(v[i] & m[i]); });
  return blockSum(n, [v](std::size_t i) { return v[i]; });
}

}  // namespace

void bindSimulation(py::module_& m)
{
  m.attr("LOG_ODDS_SCALE") = kLogOddsScale;

  m.def("count_known", &countKnown, py::arg("values"), py::arg("mask") = py::none(),
        "Number of cells of a 2-D int8 grid that are known (>= 0), or of a 2-D bool array that are true, "
        "within the bool mask of the same shape (every cell without one): coverage counting without "
        "temporary arrays.");

  py::class_<LogOddsModel>(m, "LogOddsModel",
                           "Log-odds sensor model of the probabilistic mapping (values in log-odds, stored as int16 in "
                           "units of 1/LOG_ODDS_SCALE).")
      .def(py::init([](double hit, double miss, double min, double max, double free_threshold,
                       double occupied_threshold) {
             LogOddsModel model{ fixedLogOdds(hit, "hit"),
                                 fixedLogOdds(miss, "miss"),
                                 fixedLogOdds(min, "min"),
                                 fixedLogOdds(max, "max"),
                                 fixedLogOdds(free_threshold, "free_threshold"),
                                 fixedLogOdds(occupied_threshold, "occupied_threshold") };
             try
             {
               model.validate();
             }
             catch (const std::invalid_argument& e)
             {
               throw py::value_error(e.what());
             }
             return model;
           }),
           py::arg("hit") = 0.85, py::arg("miss") = -0.4, py::arg("min") = -2.0, py::arg("max") = 3.5,
           py::arg("free_threshold") = -0.1, py::arg("occupied_threshold") = 0.1)
      .def_readonly("hit", &LogOddsModel::hit, "fixed point (units of 1/LOG_ODDS_SCALE)")
      .def_readonly("miss", &LogOddsModel::miss)
      .def_readonly("min", &LogOddsModel::min)
      .def_readonly("max", &LogOddsModel::max)
      .def_readonly("free_threshold", &LogOddsModel::free_threshold)
      .def_readonly("occupied_threshold", &LogOddsModel::occupied_threshold);

  py::class_<MapMerge>(m, "MapMerge",
                       "Per-cell counts of occupied and known robot maps: the team map (cell-wise max) kept up to date "
                       "as robot maps clear.")
      .def(py::init([](int height, int width) {
             if (height < 0 || width < 0)
               throw py::value_error("height and width must be >= 0");
             return new MapMerge(height, width);
           }),
           py::arg("height"), py::arg("width"))
      .def(
          "rebuild",
          [](MapMerge& self, const py::list& maps, py::array& merged) {
            MutableGridView out = mutableGridFromArray(merged, "merged");
            std::vector<GridView> views;
            std::vector<py::array> keep;
            for (py::handle h : maps)
            {
              keep.push_back(h.cast<py::array>());
              views.push_back(gridFromArray(keep.back(), "maps[i]"));
            }
            try
            {
              self.rebuild(views, out);
            }
            catch (const std::invalid_argument& e)
            {
              throw py::value_error(e.what());
            }
          },
          py::arg("maps"), py::arg("merged"),
          "Recomputes the counts and merged (in place) from a list of robot maps (int8, -1/0/100).");

  m.attr("COST_FREE") = kCostFree;
  m.attr("COST_INFLATED") = kCostInflated;
  m.attr("COST_INSCRIBED") = kCostInscribed;
  m.attr("COST_LETHAL") = kCostLethal;
  m.attr("COST_UNKNOWN") = kCostUnknown;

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

  py::class_<PyScanIntegrator>(m, "ScanIntegrator",
                               "Mapping with known poses: free along each beam, occupied at the hit (monotone updates: integrate; "
                               "log-odds updates: integrate_log_odds).")
      .def(py::init([](double resolution, double origin_x, double origin_y, int beam_count, double fov,
                       double range_min, double range_max) {
             return new PyScanIntegrator{ ScanIntegrator(geometryOf(resolution, origin_x, origin_y),
                                                         lidarOf(beam_count, fov, range_min, range_max)),
                                          {},
                                          {},
                                          {},
                                          {} };
           }),
           py::arg("resolution"), py::arg("origin_x") = 0.0, py::arg("origin_y") = 0.0, py::arg("beam_count") = 683,
           py::arg("fov") = kDefaultFov, py::arg("range_min") = 0.03, py::arg("range_max") = 10.6)
      .def(
          "integrate",
          [](PyScanIntegrator& self, py::array& map, double x, double y, double yaw, const py::array& ranges,
             py::object merged, py::object inflation) {
            MutableGridView view = mutableGridFromArray(map, "map");
            const int beams = checkRanges(self, ranges);
            MergeTargets targets = mergeTargets(view, merged, inflation);
            self.changed.clear();
            std::size_t n;
            if (ranges.dtype().is(py::dtype::of<float>()))
            {
              py::array_t<float, py::array::c_style | py::array::forcecast> r(ranges);
              py::gil_scoped_release release;
              n = self.integrator.integrate(view, x, y, yaw, r.data(), static_cast<std::size_t>(beams), &self.changed);
              applyChanges(self, view, targets);
            }
            else
            {
              py::array_t<double, py::array::c_style | py::array::forcecast> r(ranges);
              py::gil_scoped_release release;
              n = self.integrator.integrate(view, x, y, yaw, r.data(), static_cast<std::size_t>(beams), &self.changed);
              applyChanges(self, view, targets);
            }
            return n;
          },
          py::arg("map"), py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("ranges"), py::arg("merged") = py::none(),
          py::arg("inflation") = py::none(),
          "Integrates one scan into map (int8, in place); returns the number of cells changed in map. float64 "
          "ranges (from RayCaster.scan) are exact; float32 ones (LaserScan) use a 1e-4-cell tolerance. The "
          "changed cells are also merged (cell-wise max) into merged when given, and cells that became "
          "occupied (in merged, else in map) are stamped into the InflationLayer inflation when given.")
      .def(
          "mark_disc_free",
          [](PyScanIntegrator& self, py::array& map, double x, double y, double radius, py::object merged) {
            MutableGridView view = mutableGridFromArray(map, "map");
            MergeTargets targets = mergeTargets(view, merged, py::none());
            self.changed.clear();
            const std::size_t n = self.integrator.markDiscFree(view, x, y, radius, &self.changed);
            applyChanges(self, view, targets);
            return n;
          },
          py::arg("map"), py::arg("x"), py::arg("y"), py::arg("radius"), py::arg("merged") = py::none(),
          "Marks unknown cells with centres within radius (m) of (x, y) free (also in merged when given); returns "
          "the number changed in map.")
      .def(
          "integrate_log_odds",
          [](PyScanIntegrator& self, py::array& log_odds, py::array& map, double x, double y, double yaw,
             const py::array& ranges, const LogOddsModel& model, py::object merge, py::object merged,
             py::object inflation, py::object known, py::object unmapped) {
            MutableGridView view = mutableGridFromArray(map, "map");
            LogOddsGridView lo = logOddsFromArray(log_odds, view);
            const int beams = checkRanges(self, ranges);
            const LogOddsTargets targets = logOddsTargets(view, merge, merged, inflation, known);
            py::array_t<uint8_t, py::array::c_style | py::array::forcecast> flags;
            const uint8_t* unmapped_beams = nullptr;
            if (!unmapped.is_none())
            {
              flags = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>(unmapped);
              if (flags.ndim() != 1 || static_cast<int>(flags.shape(0)) != beams)
                throw py::value_error("unmapped must be a 1-D array of " + std::to_string(beams) +
                                      " beam flags (one per reading)");
              unmapped_beams = flags.data();
            }
            self.changes.clear();
            std::size_t n;
            if (ranges.dtype().is(py::dtype::of<float>()))
            {
              py::array_t<float, py::array::c_style | py::array::forcecast> r(ranges);
              py::gil_scoped_release release;
              n = self.integrator.integrateLogOdds(lo, view, model, x, y, yaw, r.data(),
                                                   static_cast<std::size_t>(beams), &self.changes, unmapped_beams);
              applyLogOddsChanges(self, targets);
            }
            else
            {
              py::array_t<double, py::array::c_style | py::array::forcecast> r(ranges);
              py::gil_scoped_release release;
              n = self.integrator.integrateLogOdds(lo, view, model, x, y, yaw, r.data(),
                                                   static_cast<std::size_t>(beams), &self.changes, unmapped_beams);
              applyLogOddsChanges(self, targets);
            }
            return n;
          },
          py::arg("log_odds"), py::arg("map"), py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("ranges"),
          py::arg("model"), py::arg("merge") = py::none(), py::arg("merged") = py::none(),
          py::arg("inflation") = py::none(), py::arg("known") = py::none(), py::arg("unmapped") = py::none(),
          "Integrates one scan with the log-odds rule into log_odds (int16) and map (int8, kept equal to the "
          "model's classes), in place; returns the number of map values changed. The map's changes go into "
          "merged through the MapMerge merge when given (else map is the team map); the team map's changes "
          "stamp / unstamp the InflationLayer inflation and set known (ever-known mask) when given. unmapped: "
          "per-beam flags (bool / uint8); a flagged beam's return is no obstacle of the map (a teammate): the "
          "cells before it get the miss, its end cell nothing.")
      .def(
          "clear_disc_log_odds",
          [](PyScanIntegrator& self, py::array& log_odds, py::array& map, double x, double y, double radius,
             const LogOddsModel& model, py::object merge, py::object merged, py::object inflation, py::object known) {
            MutableGridView view = mutableGridFromArray(map, "map");
            LogOddsGridView lo = logOddsFromArray(log_odds, view);
            const LogOddsTargets targets = logOddsTargets(view, merge, merged, inflation, known);
            self.changes.clear();
            const std::size_t n = self.integrator.clearDiscLogOdds(lo, view, model, x, y, radius, &self.changes);
            applyLogOddsChanges(self, targets);
            return n;
          },
          py::arg("log_odds"), py::arg("map"), py::arg("x"), py::arg("y"), py::arg("radius"), py::arg("model"),
          py::arg("merge") = py::none(), py::arg("merged") = py::none(), py::arg("inflation") = py::none(),
          py::arg("known") = py::none(),
          "Sets the log-odds of cells with centres within radius (m) of (x, y) to the model's min (free: the robot "
          "stands there); changes go on as in integrate_log_odds. Returns the number of map values changed.");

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
