// Mapping for Python (coexplore._core): the log-odds model, the team map's merge counts, scan
// integration (mapping with known poses) and coverage counting. Thin: checks arguments, converts arrays.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bindings_sim.h"
#include "coexplore/map_merge.h"
#include "coexplore/scan_integration.h"

namespace coexplore
{
namespace
{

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

/** Cells of @p values (int8: known, >= 0; bool: true) where @p mask is true (all without one). */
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

void bindMapModels(py::module_& m)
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
}

void bindScanIntegrator(py::module_& m)
{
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
}

}  // namespace coexplore
