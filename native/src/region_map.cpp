#include "region_map.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hull.h"
#include "visibility.h"

namespace clutter {

namespace {

// Whether p lies in the counter-clockwise convex polygon (on its boundary too).
bool insideConvex(const std::vector<std::array<double, 2>>& hull, double x, double y) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto &a = hull[i], &b = hull[(i + 1) % hull.size()];
    if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < 0) return false;
  }
  return true;
}

}  // namespace

RegionMap::RegionMap(const RegionShape& shape, const Bounds& bounds, double cell, double margin, double clearance,
                     double maxPileHeight, const RayScene* rays, double offset)
    : surface_(shape.height),
      pileTop_(shape.height + maxPileHeight),
      cell_(cell),
      x0_(bounds.min.x - margin),
      y0_(bounds.min.y - margin) {
  columns_ = std::max(1, static_cast<int>(std::ceil((bounds.max.x - bounds.min.x + 2 * margin) / cell)));
  rows_ = std::max(1, static_cast<int>(std::ceil((bounds.max.y - bounds.min.y + 2 * margin) / cell)));
  cells_.resize(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_));
  // The surface where it lies within this of the region's plane (a real top is not flat), so
  // that the upward ray does not start under it and find it; below half the clearance, so that
  // the downward ray starts under what is over all the region. Over part of it (the clearance is
  // the most the rays found), the ray may start inside what is there, which it tells.
  const double lift = std::min(2 * cell, 0.5 * clearance);
  for (int row = 0; row < rows_; ++row)
    for (int column = 0; column < columns_; ++column) {
      const double x = x0_ + (column + 0.5) * cell, y = y0_ + (row + 0.5) * cell;
      if (!shape.contains(x, y)) continue;
      Cell& c = cells_[static_cast<std::size_t>(row * columns_ + column)];
      c.standing = kFurniture;
      c.support = surface_;
      c.ceiling = surface_ + clearance;
      if (!rays) continue;
      bool inside = false;
      const double down = rays->firstHit({x, y, surface_ + lift}, {0, 0, -1}, &inside);
      if (down <= 2 * lift) c.support = surface_ + lift - down;
      // Started inside what stands on the surface or leans low over it (a bin's wall, a lamp's
      // base, a sofa's back): no room here. The upward ray would find that object's top.
      if (down <= 2 * lift && inside) {
        c.ceiling = c.support;
        continue;
      }
      c.ceiling = std::min(c.ceiling, c.support + offset + rays->firstHit({x, y, c.support + offset}, kWorldUp));
    }
}

const RegionMap::Cell* RegionMap::cellAt(double x, double y) const {
  const int column = static_cast<int>(std::floor((x - x0_) / cell_)),
            row = static_cast<int>(std::floor((y - y0_) / cell_));
  if (column < 0 || row < 0 || column >= columns_ || row >= rows_) return nullptr;
  return &at(column, row);
}

RegionMap::Footprint RegionMap::Footprint::of(const std::vector<Vec3>& points) {
  Footprint f;
  std::vector<std::array<double, 2>> corners;
  for (const Vec3& p : points) {
    corners.push_back({p.x, p.y});
    f.top = std::max(f.top, p.z);
    f.bottom = std::min(f.bottom, p.z);
  }
  f.hull = convexHull2D(corners);
  for (const auto& p : f.hull) f.plan.extend({p[0], p[1], 0});
  return f;
}

void RegionMap::commit(const Footprint& footprint, int id, bool carries) {
  const auto& hull = footprint.hull;
  const double top = footprint.top, bottom = footprint.bottom;
  if (hull.size() < 3) return;  // covers no area
  const Bounds& plan = footprint.plan;
  const int c0 = std::max(0, static_cast<int>(std::floor((plan.min.x - x0_) / cell_ - 0.5)));
  const int c1 = std::min(columns_ - 1, static_cast<int>(std::ceil((plan.max.x - x0_) / cell_ - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::floor((plan.min.y - y0_) / cell_ - 0.5)));
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::ceil((plan.max.y - y0_) / cell_ - 0.5)));
  for (int row = r0; row <= r1; ++row)
    for (int column = c0; column <= c1; ++column) {
      Cell& c = cells_[static_cast<std::size_t>(row * columns_ + column)];
      // An item above the ceiling stands on another surface (the shelf over this one).
      if (c.standing == kOutside || top <= c.support || bottom >= c.ceiling) continue;
      if (!insideConvex(hull, x0_ + (column + 0.5) * cell_, y0_ + (row + 0.5) * cell_)) continue;
      c.support = top;
      c.standing = id;
      c.carries = carries;
    }
}

bool RegionMap::open(const Cell& c, double thickness) const {
  if (c.standing == kOutside || !c.carries) return false;
  // On clutter a pile may not pass the pile limit (or the item's own height over the surface).
  const double ceiling =
      c.standing == kFurniture ? c.ceiling : std::min(c.ceiling, std::max(pileTop_, surface_ + thickness + 0.01));
  return c.support + thickness < ceiling;
}

double RegionMap::squareFor(const Vec3& size) { return sortedComponents(size)[1] / std::sqrt(2.0); }

bool RegionMap::roomFor(const Vec3& size) const {
  const std::array<double, 3> d = sortedComponents(size);
  // The square in cells, less one for the grid's offset.
  const int side = std::max(1, static_cast<int>(std::floor(squareFor(size) / cell_)) - 1);
  // Per cell, the side of the largest square ending there of cells open or off the region (an
  // item may hang over its edge), and the open cells up to it in its column's rows (for the
  // square's count: it holds room when some of it lies on the region).
  const auto width = static_cast<std::size_t>(columns_) + 1;
  std::vector<int> before(width, 0), now(width, 0);
  std::vector<int> openAbove(static_cast<std::size_t>(rows_ + 1) * width, 0);  // prefix sums of open cells
  for (int row = 0; row < rows_; ++row) {
    for (int column = 0; column < columns_; ++column) {
      const Cell& c = at(column, row);
      const auto k = static_cast<std::size_t>(column) + 1, here = static_cast<std::size_t>(row + 1) * width + k;
      const bool isOpen = open(c, d[0]);
      openAbove[here] = isOpen + openAbove[here - 1] + openAbove[here - width] - openAbove[here - width - 1];
      now[k] = c.standing == kOutside || isOpen ? 1 + std::min({before[k], before[k - 1], now[k - 1]}) : 0;
      if (now[k] < side) continue;
      const auto s = static_cast<std::size_t>(side);
      const int inside =
          openAbove[here] - openAbove[here - s] - openAbove[here - s * width] + openAbove[here - s * width - s];
      if (inside > 0) return true;
    }
    std::swap(before, now);
  }
  return false;
}

std::int64_t RegionMap::capacity(const std::vector<Vec3>& sizes) const {
  double most = 0;
  for (const Vec3& s : sizes) {
    const std::array<double, 3> d = sortedComponents(s);
    for (std::size_t up = 0; up < 3; ++up) {
      std::size_t openCells = 0;
      for (const Cell& c : cells_) openCells += open(c, d[up]);
      most = std::max(most, static_cast<double>(openCells) * cell_ * cell_ * d[up] / (d[0] * d[1] * d[2]));
    }
  }
  return static_cast<std::int64_t>(std::floor(most));
}

double regionMapCell(const std::vector<Vec3>& itemSizes, const Bounds& regionBounds) {
  std::vector<double> smallest;
  for (const Vec3& s : itemSizes) smallest.push_back(sortedComponents(s)[0]);
  double cell = 0.01;  // m, without items
  if (!smallest.empty()) {
    std::nth_element(smallest.begin(), smallest.begin() + static_cast<std::ptrdiff_t>(smallest.size() / 2),
                     smallest.end());
    cell = smallest[smallest.size() / 2] / 3;
  }
  const double area = (regionBounds.max.x - regionBounds.min.x) * (regionBounds.max.y - regionBounds.min.y);
  return std::max(cell, std::sqrt(area / static_cast<double>(kMaxRegionCells)));
}

}  // namespace clutter
