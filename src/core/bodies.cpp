#include "coexplore/bodies.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
/** Buckets beyond this many per axis are merged (a huge world with small buckets would waste memory). */
constexpr int kMaxBucketsPerAxis = 4096;
}  // namespace

DiscBodies::DiscBodies(const GridGeometry& geometry, int height, int width, double bucket_size)
  : origin_x_(geometry.origin_x), origin_y_(geometry.origin_y)
{
  geometry.validate();
  if (height < 0 || width < 0)
    throw std::invalid_argument("grid shape must be non-negative, got " + std::to_string(height) + "x" +
                                std::to_string(width));
  if (!(bucket_size > 0.0) || !std::isfinite(bucket_size))
    throw std::invalid_argument("bucket_size must be a positive number of metres, got " + std::to_string(bucket_size));
  const double extent_x = std::max(1, width) * geometry.resolution;
  const double extent_y = std::max(1, height) * geometry.resolution;
  bucket_size_ = std::max({ bucket_size, extent_x / kMaxBucketsPerAxis, extent_y / kMaxBucketsPerAxis });
  cols_ = std::max(1, static_cast<int>(std::ceil(extent_x / bucket_size_)));
  rows_ = std::max(1, static_cast<int>(std::ceil(extent_y / bucket_size_)));
  buckets_.resize(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_));
}

const DiscBodies::Body& DiscBodies::body(int index) const
{
  if (index < 0 || static_cast<std::size_t>(index) >= bodies_.size())
    throw std::out_of_range("body index " + std::to_string(index) + " out of range 0.." +
                            std::to_string(static_cast<long>(bodies_.size()) - 1));
  return bodies_[static_cast<std::size_t>(index)];
}

int DiscBodies::bucketCol(double x) const
{
  const double c = std::floor((x - origin_x_) / bucket_size_);
  // NaN and far-away positions clamp to the edge buckets (comparisons with NaN are false).
  return c >= 0.0 ? (c < cols_ ? static_cast<int>(c) : cols_ - 1) : 0;
}

int DiscBodies::bucketRow(double y) const
{
  const double r = std::floor((y - origin_y_) / bucket_size_);
  return r >= 0.0 ? (r < rows_ ? static_cast<int>(r) : rows_ - 1) : 0;
}

int DiscBodies::add(double x, double y, double radius)
{
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("body radius must be a finite number >= 0, got " + std::to_string(radius));
  if (!std::isfinite(x) || !std::isfinite(y))
    throw std::invalid_argument("body position must be finite");
  Body b;
  b.x = x;
  b.y = y;
  b.radius = radius;
  b.bucket = bucketOf(x, y);
  const int index = static_cast<int>(bodies_.size());
  bodies_.push_back(b);
  buckets_[b.bucket].push_back(index);
  max_radius_ = std::max(max_radius_, radius);
  return index;
}

void DiscBodies::setPosition(int index, double x, double y)
{
  body(index);  // range check
  if (!std::isfinite(x) || !std::isfinite(y))
    throw std::invalid_argument("body position must be finite");
  Body& b = bodies_[static_cast<std::size_t>(index)];
  b.x = x;
  b.y = y;
  const std::size_t bucket = bucketOf(x, y);
  if (bucket == b.bucket)
    return;
  std::vector<int>& old = buckets_[b.bucket];
  old.erase(std::find(old.begin(), old.end(), index));
  buckets_[bucket].push_back(index);
  b.bucket = bucket;
}

void DiscBodies::setAlive(int index, bool alive)
{
  body(index);
  bodies_[static_cast<std::size_t>(index)].alive = alive;
}

int DiscBodies::firstOverlap(int index, double x, double y) const
{
  const double r = body(index).radius;
  int found = -1;
  forEachCandidate(x, y, r + max_radius_, [&](int j) {
    if (j == index || (found >= 0 && found < j))
      return;
    const Body& o = bodies_[static_cast<std::size_t>(j)];
    const double dx = o.x - x, dy = o.y - y, reach = o.radius + r;
    if (dx * dx + dy * dy < reach * reach)
      found = j;  // the lowest index wins, whatever the bucket order
  });
  return found;
}

std::size_t DiscBodies::countNear(double distance) const
{
  const double d2 = distance * distance;
  std::size_t count = 0;
  for (std::size_t i = 0; i < bodies_.size(); ++i)
  {
    const Body& b = bodies_[i];
    if (!b.alive)
      continue;
    bool near = false;
    forEachCandidate(b.x, b.y, distance, [&](int j) {
      if (near || static_cast<std::size_t>(j) == i)
        return;
      const Body& o = bodies_[static_cast<std::size_t>(j)];
      const double dx = o.x - b.x, dy = o.y - b.y;
      near = o.alive && dx * dx + dy * dy <= d2;
    });
    count += near ? 1 : 0;
  }
  return count;
}

}  // namespace coexplore
