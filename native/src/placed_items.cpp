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
  const Entry entry{id, items[static_cast<std::size_t>(id)].bounds};
  const CellSpan s = span(entry.bounds);
  if (!s.small) {
    oversized.push_back(entry);
    return;
  }
  forCells(s, [&](std::uint64_t k) { grid[k].push_back(entry); });
}

void PlacedItems::unindex(int id) {
  const CellSpan s = span(items[static_cast<std::size_t>(id)].bounds);
  auto drop = [id](std::vector<Entry>& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [id](const Entry& e) { return e.id == id; }), v.end());
  };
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

template <class F>
void PlacedItems::visitNear(const Bounds& query, F&& f) const {
  const CellSpan s = span(query);
  if (s.small) {
    auto take = [&](const Entry& e) {
      if (overlaps(e.bounds, query)) f(e.id);
    };
    forCells(s, [&](std::uint64_t k) {
      auto it = grid.find(k);
      if (it != grid.end())
        for (const Entry& e : it->second) take(e);
    });
    for (const Entry& e : oversized) take(e);
  } else {
    for (std::size_t id = 0; id < items.size(); ++id)
      if (!items[id].removed && overlaps(items[id].bounds, query)) f(static_cast<int>(id));
  }
}

std::vector<int> PlacedItems::near(const Bounds& query) const {
  std::vector<int> found;
  visitNear(query, [&](int id) { found.push_back(id); });
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

namespace {

// Distance along a downward ray from `origin` to an item's box (slab test), or +infinity.
double downwardHit(const Vec3& origin, const PlacedItem& item) {
  const Vec3 d{0, 0, -1};
  const OrientedBox& box = item.box;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Vec3& axis = item.axes[static_cast<std::size_t>(i)];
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

}  // namespace

void PlacedItems::surfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                                std::vector<double>& heights, std::vector<char>& carries,
                                std::vector<int>* found) const {
  heights.assign(points.size(), -std::numeric_limits<double>::infinity());
  carries.assign(points.size(), 1);
  if (found) found->assign(points.size(), -1);
  const double reach = top - bottom;
  if (!(reach > 0) || points.empty()) return;
  Bounds columns;
  for (const auto& p : points) {
    columns.extend({p[0], p[1], bottom});
    columns.extend({p[0], p[1], top});
  }
  const std::vector<int> ids = near(columns);  // sorted: of equally near items the first placed answers
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double x = points[i][0], y = points[i][1];
    double nearest = std::numeric_limits<double>::infinity();
    int hit = -1;
    for (int id : ids) {
      const PlacedItem& item = items[static_cast<std::size_t>(id)];
      if (x < item.bounds.min.x || x > item.bounds.max.x || y < item.bounds.min.y || y > item.bounds.max.y) continue;
      const double d = downwardHit({x, y, top}, item);
      if (d < nearest) nearest = d, hit = id;
    }
    if (hit >= 0 && nearest <= reach) {
      heights[i] = top - nearest;
      carries[i] = items[static_cast<std::size_t>(hit)].carries;
      if (found) (*found)[i] = hit;
    }
  }
}

double PlacedItems::highestUnder(const OrientedBox& box, double ceiling, bool* carries) {
  Bounds column = boxBounds(box);
  column.min.z = -INFINITY;
  column.max.z = ceiling;
  const auto mine = footprintHull(box);
  // The highest, and of equals the lowest id, as a pass over near(column) in order takes it.
  double top = -INFINITY;
  int under = -1;
  visitNear(column, [&](int id) {
    const auto& item = items[static_cast<std::size_t>(id)];
    const double z = item.bounds.max.z;
    if (z > ceiling || z < top || (z == top && (under < 0 || id >= under))) return;
    if (convexPolygonsOverlap2D(mine, item.footprint)) top = z, under = id;
  });
  if (carries && under >= 0) *carries = items[static_cast<std::size_t>(under)].carries;
  return top;
}

}  // namespace clutter::detail
