// The placed items and their neighbourhood grid, and the queries that read them alone.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hull.h"
#include "physics_parts.h"

namespace clutter::detail {

PlacedItems::CellSpan PlacedItems::span(const Bounds& b) const {
  const double c = gridCell;
  // Clamped first, so that no bound casts out of range (nor a NaN to anything).
  auto cell = [c](double v) { return static_cast<std::int64_t>(std::floor(std::clamp(v / c, -1e15, 1e15))); };
  CellSpan s{cell(b.min.x), cell(b.max.x), cell(b.min.y), cell(b.max.y), false};
  s.small = s.x1 - s.x0 < kMaxCells && s.y1 - s.y0 < kMaxCells && (s.x1 - s.x0 + 1) * (s.y1 - s.y0 + 1) <= kMaxCells;
  return s;
}

void PlacedItems::index(int id) {
  const CellSpan s = span(items[static_cast<std::size_t>(id)].bounds);
  if (!s.small) {
    oversized.push_back(id);
    return;
  }
  forCells(s, [&](std::uint64_t k) { grid[k].push_back(id); });
}

void PlacedItems::unindex(int id) {
  const CellSpan s = span(items[static_cast<std::size_t>(id)].bounds);
  auto drop = [id](std::vector<int>& v) { v.erase(std::remove(v.begin(), v.end(), id), v.end()); };
  if (!s.small) {
    drop(oversized);
    return;
  }
  forCells(s, [&](std::uint64_t k) { drop(grid[k]); });
}

void PlacedItems::move(int id, const Pose& to) {
  unindex(id);
  poseItem(items[static_cast<std::size_t>(id)], to);
  index(id);
}

std::vector<int> PlacedItems::near(const Bounds& query) {
  std::vector<int> found;
  auto take = [&](int id) {
    if (overlaps(items[static_cast<std::size_t>(id)].bounds, query)) found.push_back(id);
  };
  const CellSpan s = span(query);
  if (s.small) {
    forCells(s, [&](std::uint64_t k) {
      auto it = grid.find(k);
      if (it != grid.end())
        for (int id : it->second) take(id);
    });
    for (int id : oversized) take(id);
  } else {
    for (std::size_t id = 0; id < items.size(); ++id)
      if (!items[id].removed) take(static_cast<int>(id));
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

namespace {

// Distance along a downward ray from `origin` to an oriented box (slab test), or +infinity.
double downwardHit(const Vec3& origin, const OrientedBox& box) {
  const Vec3 d{0, 0, -1};
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Vec3 axis = box.axis(i);
    const double e = dot(axis, box.centre - origin), f = dot(axis, d), h = box.halfExtents[i];
    if (std::fabs(f) < 1e-12) {
      if (std::fabs(e) > h) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (e - h) / f, b = (e + h) / f;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

// The XY convex hull of a box's corners, counter-clockwise.
std::vector<std::array<double, 2>> footprintHull(const OrientedBox& box) {
  std::vector<std::array<double, 2>> p;
  for (const Vec3& c : box.corners()) p.push_back({c.x, c.y});
  return convexHull2D(std::move(p));
}

}  // namespace

double PlacedItems::surfaceBelow(double x, double y, double top, double bottom, bool* carries) {
  const double reach = top - bottom;
  if (!(reach > 0)) return -std::numeric_limits<double>::infinity();
  Bounds column;
  column.extend({x, y, bottom});
  column.extend({x, y, top});
  double nearest = std::numeric_limits<double>::infinity();
  for (int id : near(column)) {
    const auto& item = items[static_cast<std::size_t>(id)];
    const double d = downwardHit({x, y, top}, item.box);
    if (d < nearest) {
      nearest = d;
      if (carries) *carries = item.carries;
    }
  }
  return nearest <= reach ? top - nearest : -std::numeric_limits<double>::infinity();
}

double PlacedItems::highestUnder(const OrientedBox& box, double ceiling, bool* carries) {
  Bounds column = boxBounds(box);
  column.min.z = -INFINITY;
  column.max.z = ceiling;
  const auto mine = footprintHull(box);
  double top = -INFINITY;
  for (int id : near(column)) {
    const auto& item = items[static_cast<std::size_t>(id)];
    if (item.bounds.max.z > ceiling || item.bounds.max.z <= top) continue;
    if (convexPolygonsOverlap2D(mine, footprintHull(item.box))) {
      top = item.bounds.max.z;
      if (carries) *carries = item.carries;
    }
  }
  return top;
}

}  // namespace clutter::detail
