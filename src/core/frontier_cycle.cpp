#include "coexplore/frontier_cycle.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
/** CPU seconds of the calling thread (the machine may be shared: wall time is not ours). */
double threadSeconds()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/** Thread CPU seconds since @p since, and restarts it. */
double lap(double& since)
{
  const double now = threadSeconds();
  const double s = now - since;
  since = now;
  return s;
}
}  // namespace

FrontierCycle::FrontierCycle(FrontierCycleOptions options)
  : options_(options)
  , search_(options.occupied_threshold)
  , wavefront_(TraversalOptions{ options.occupied_threshold, false })
  , graph_(TraversalOptions{ options.occupied_threshold, false })
  , cspace_(options.occupied_threshold)
{
  if (!(options.footprint_radius >= 0.0) || !std::isfinite(options.footprint_radius))
    throw std::invalid_argument("footprint_radius must be a finite number of cells >= 0");
  if (!(options.view_distance >= 0.0) || !std::isfinite(options.view_distance))
    throw std::invalid_argument("view_distance must be a finite number of cells >= 0");
  if (!(options.end_view_distance >= 0.0) || !std::isfinite(options.end_view_distance))
    throw std::invalid_argument("end_view_distance must be a finite number of cells >= 0");
  if (options.distance_downsample < 1)
    throw std::invalid_argument("distance_downsample must be >= 1, got " + std::to_string(options.distance_downsample));
  if (!(options.robot_clear_radius >= 0.0) || !std::isfinite(options.robot_clear_radius))
    throw std::invalid_argument("robot_clear_radius must be a finite number of cells >= 0");
  const int reach = static_cast<int>(std::floor(options.robot_clear_radius));
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc)
      if (options.robot_clear_radius > 0.0 &&
          static_cast<double>(dr * dr + dc * dc) <= options.robot_clear_radius * options.robot_clear_radius)
        clear_offsets_.push_back(Cell{ dr, dc });
}

void FrontierCycle::clearAround(const GridView& grid, const Cell& centre, bool& copied)
{
  if (!grid.contains(centre))
    return;
  for (const Cell& d : clear_offsets_)
  {
    const int r = centre.row + d.row, c = centre.col + d.col;
    if (!grid.contains(r, c))
      continue;
    const std::size_t i = grid.index(r, c);
    if (!isOccupied(copied ? cleared_[i] : grid.data[i], options_.occupied_threshold))
      continue;
    if (!copied)
    {
      cleared_.assign(grid.data, grid.data + grid.size());
      copied = true;
    }
    cleared_[i] = 0;
  }
}

GridView FrontierCycle::clearRobots(const GridView& grid, const std::vector<Cell>& robot_cells,
                                    const std::vector<Cell>* trail)
{
  bool copied = false;
  for (const Cell& robot : robot_cells)
    clearAround(grid, robot, copied);
  if (trail)
    for (const Cell& cell : *trail)
      clearAround(grid, cell, copied);
  return copied ? GridView(cleared_.data(), grid.height, grid.width) : grid;
}

bool FrontierCycle::usableRobotCell(const GridView& grid, const Cell& cell) const
{
  return grid.contains(cell) && !isOccupied(grid.at(cell.row, cell.col), options_.occupied_threshold);
}

bool FrontierCycle::viewpointOfAnyCell(const GridView& grid, GridFrontier& f, double view_distance,
                                       const std::vector<Cell>* tried)
{
  Cell view;
  for (const Cell& c : f.cells)
    if ((!tried || std::find(tried->begin(), tried->end(), c) == tried->end()) &&
        cspace_.viewpoint(grid, c, view_distance, view))
    {
      f.target = c;
      f.goal = view;
      return true;
    }
  return false;
}

bool FrontierCycle::placeViewpoint(const GridView& grid, GridFrontier& f, bool end)
{
  Cell view;
  tried_.clear();
  if (cspace_.viewpoint(grid, f.target, options_.view_distance, view))
  {
    f.goal = view;
    return true;
  }
  tried_.push_back(f.target);
  // Other cells spread evenly over the frontier, in the order of its cells.
  const std::size_t k = f.cells.size();
  const std::size_t extra = std::min(options_.extra_view_targets, k > 1 ? k - 1 : 0);
  for (std::size_t e = 1; e <= extra; ++e)
  {
    const Cell& c = f.cells[(e * k) / (extra + 1)];
    if (c == f.target)
      continue;
    if (cspace_.viewpoint(grid, c, options_.view_distance, view))
    {
      f.target = c;
      f.goal = view;
      return true;
    }
    tried_.push_back(c);
  }
  // The end pass: the last frontiers are not dropped for want of a near viewpoint at the few
  // sampled cells (the file comment of frontier_cycle.h). The sampled cells have none within
  // view_distance (viewpoint() is a function of grid, cell and distance), so that retry skips them.
  if (!end || options_.end_view_distance <= 0.0)
    return false;
  return viewpointOfAnyCell(grid, f, options_.view_distance, &tried_) ||
         (options_.end_view_distance > options_.view_distance &&
          viewpointOfAnyCell(grid, f, options_.end_view_distance));
}

void FrontierCycle::run(const GridView& map, const std::vector<Cell>& robot_cells, FrontierCycleResult& result,
                        const InflationLayer* layer, const std::vector<Cell>* trail)
{
  ++timings_.runs;
  // Everything after the extraction plans on the map without the robots' mapped bodies: cleared
  // once for both passes.
  double clock = threadSeconds();
  const GridView grid = clearRobots(map, robot_cells, trail);
  if (grid.data != map.data)
    layer = nullptr;
  timings_.frontiers += lap(clock);
  runPass(map, grid, robot_cells, result, layer, options_.min_size, false);
  // The end of an exploration: no frontier of min_size left; the small ones with unknown space
  // behind them (the file comment of frontier_cycle.h).
  if (result.frontiers.empty() && options_.end_open_unknown != std::numeric_limits<std::size_t>::max())
    runPass(map, grid, robot_cells, result, layer, 1, true);
}

void FrontierCycle::markNearOccupied(const GridView& map)
{
  const int k = std::max(0, options_.open_unknown_clearance);
  near_.assign(map.size(), 0);
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c)
    {
      if (!isOccupied(map.at(r, c), options_.occupied_threshold))
        continue;
      for (int rr = std::max(0, r - k); rr <= std::min(map.height - 1, r + k); ++rr)
        for (int cc = std::max(0, c - k); cc <= std::min(map.width - 1, c + k); ++cc)
          near_[map.index(rr, cc)] = 1;
    }
  seen_.assign(map.size(), 0);
  seen_mark_ = 0;
}

bool FrontierCycle::hasOpenUnknownBehind(const GridView& map, const GridFrontier& f)
{
  const std::size_t need = options_.end_open_unknown;
  if (need == 0)
    return true;
  ++seen_mark_;
  queue_.clear();
  const int dr[4] = { 1, -1, 0, 0 };
  const int dc[4] = { 0, 0, 1, -1 };
  auto visit = [&](int r, int c) {
    if (!map.contains(r, c))
      return;
    const std::size_t i = map.index(r, c);
    if (seen_[i] == seen_mark_ || near_[i] || !isUnknown(map.data[i]))
      return;
    seen_[i] = seen_mark_;
    queue_.push_back(i);
  };
  for (const Cell& cell : f.cells)
    for (int d = 0; d < 4; ++d)
      visit(cell.row + dr[d], cell.col + dc[d]);
  for (std::size_t head = 0; head < queue_.size() && queue_.size() < need; ++head)
  {
    const int r = static_cast<int>(queue_[head] / static_cast<std::size_t>(map.width));
    const int c = static_cast<int>(queue_[head] % static_cast<std::size_t>(map.width));
    for (int d = 0; d < 4; ++d)
      visit(r + dr[d], c + dc[d]);
  }
  return queue_.size() >= need;
}

void FrontierCycle::runPass(const GridView& map, const GridView& grid, const std::vector<Cell>& robot_cells,
                            FrontierCycleResult& result, const InflationLayer* layer, std::size_t min_size, bool end)
{
  const double inf = std::numeric_limits<double>::infinity();
  double clock = threadSeconds();
  std::vector<GridFrontier> all = search_.find(map, min_size);
  if (end)
  {
    markNearOccupied(map);
    std::vector<GridFrontier> open;
    for (GridFrontier& f : all)
      if (hasOpenUnknownBehind(map, f))
        open.push_back(std::move(f));
    all.swap(open);
  }
  timings_.frontiers += lap(clock);
  const std::size_t n = robot_cells.size();
  std::vector<Cell> usable_cells;
  std::vector<std::size_t> usable_rows;
  GridView wave_grid = grid;
  if (options_.footprint_radius > 0.0)
  {
    if (layer)
    {
      if (layer->inscribedRadius() != options_.footprint_radius)
        throw std::invalid_argument("the inflation layer's inscribed radius differs from footprint_radius");
      cspace_.build(grid, *layer);
    }
    else
      cspace_.build(grid, options_.footprint_radius);
    wave_grid = cspace_.view();
    for (std::size_t i = 0; i < n; ++i)
    {
      Cell start;
      if (cspace_.seed(robot_cells[i], start))
      {
        usable_cells.push_back(start);
        usable_rows.push_back(i);
      }
    }
    // At full resolution the first robot's wave runs to the end of its component before the
    // goals are known: it gives the flood that component (the same graph) and, once the goals
    // are placed, that robot's distances, so the reachable area is not walked twice.
    complete_wave_ = options_.distance_downsample <= 1 && !usable_cells.empty() && !all.empty();
    if (options_.distance_downsample > 1)
    {
      // The coarse layer's components give the flood (the same cells), without a fine pass.
      timings_.cspace += lap(clock);
      graph_.update(cspace_.view(), options_.distance_downsample);
      timings_.coarse += lap(clock);
      // As at full resolution: when distances follow, the first robot's complete search is the
      // flood of its component, and its row of the distances is read off it afterwards.
      if (!usable_cells.empty() && !all.empty())
        graph_.floodSearching(usable_cells);
      else
        graph_.flood(usable_cells);
      cspace_.floodFrom(graph_);
    }
    else if (complete_wave_)
    {
      timings_.cspace += lap(clock);
      wavefront_.completeFrom(cspace_.view(), usable_cells[0]);
      timings_.distances += lap(clock);
      cspace_.flood(usable_cells, wavefront_);
    }
    else
      cspace_.flood(usable_cells);
    timings_.cspace += lap(clock);
    if (!usable_cells.empty())
    {
      // Goals become viewpoints; a frontier no reachable cell sees is dropped.
      std::vector<GridFrontier> seen;
      seen.reserve(all.size());
      for (GridFrontier& f : all)
        if (placeViewpoint(grid, f, end))
          seen.push_back(std::move(f));
      all.swap(seen);
    }
    timings_.viewpoints += lap(clock);
  }
  else
  {
    complete_wave_ = false;
    for (std::size_t i = 0; i < n; ++i)
      if (usableRobotCell(grid, robot_cells[i]))
      {
        usable_cells.push_back(robot_cells[i]);
        usable_rows.push_back(i);
      }
    if (options_.distance_downsample > 1 && !usable_cells.empty() && !all.empty())
    {
      timings_.frontiers += lap(clock);
      graph_.update(grid, options_.distance_downsample);
      timings_.coarse += lap(clock);
    }
  }
  targets_.clear();
  for (const GridFrontier& f : all)
    targets_.push_back(f.goal);
  const std::size_t m = all.size();
  std::vector<double> dist(n * m, inf);
  if (!usable_cells.empty() && m > 0)
  {
    if (options_.distance_downsample > 1)
      graph_.distances(usable_cells, targets_, row_);
    else if (complete_wave_)
    {
      // Row 0 from the complete wave, the others searched on its template (same grid).
      std::vector<double> first(m);
      for (std::size_t j = 0; j < m; ++j)
        first[j] = wavefront_.distanceTo(targets_[j]);
      const std::vector<Cell> others(usable_cells.begin() + 1, usable_cells.end());
      wavefront_.distancesKept(wave_grid, others, targets_, row_);
      row_.insert(row_.begin(), first.begin(), first.end());
    }
    else
      wavefront_.distances(wave_grid, usable_cells, targets_, row_);
    for (std::size_t k = 0; k < usable_rows.size(); ++k)
      std::copy(row_.begin() + static_cast<std::ptrdiff_t>(k * m), row_.begin() + static_cast<std::ptrdiff_t>((k + 1) * m),
                dist.begin() + static_cast<std::ptrdiff_t>(usable_rows[k] * m));
  }
  timings_.distances += lap(clock);
  // Keep a frontier when some robot reaches it (or when no robot could be placed at all).
  std::vector<std::size_t> keep;
  for (std::size_t j = 0; j < m; ++j)
  {
    bool reachable = usable_cells.empty();
    for (std::size_t i = 0; i < n && !reachable; ++i)
      reachable = std::isfinite(dist[i * m + j]);
    if (reachable)
      keep.push_back(j);
  }
  result.frontiers.clear();
  result.distances.assign(n * keep.size(), inf);
  for (std::size_t k = 0; k < keep.size(); ++k)
  {
    result.frontiers.push_back(std::move(all[keep[k]]));
    for (std::size_t i = 0; i < n; ++i)
      result.distances[i * keep.size() + k] = dist[i * m + keep[k]];
  }
  timings_.rest += lap(clock);
}

}  // namespace coexplore
