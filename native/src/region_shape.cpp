#include "clutter/region_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "clutter/regions.h"

namespace clutter {

RegionShape regionShape(const Region& region) {
  RegionShape shape;
  shape.height = region.centroid.z;
  for (const auto& loop : region.boundaryLoops) {
    std::vector<std::array<double, 2>> flat;
    for (const Vec3& p : loop) flat.push_back({p.x, p.y});
    shape.loops.push_back(std::move(flat));
  }
  return shape;
}

bool RegionShape::contains(double x, double y) const {
  // Even-odd crossing count over every loop: holes flip insideness back without needing orientation.
  bool inside = false;
  for (const auto& loop : loops) {
    const std::size_t n = loop.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const auto &a = loop[i], &b = loop[j];
      if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
    }
  }
  return inside;
}

double RegionShape::nearestEdge(double x, double y, std::array<double, 2>* direction) const {
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 2> dir{1, 0};
  for (const auto& loop : loops) {
    const std::size_t n = loop.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto &a = loop[i], &b = loop[(i + 1) % n];
      const double ex = b[0] - a[0], ey = b[1] - a[1];
      const double len2 = ex * ex + ey * ey;
      if (!(len2 > 0)) continue;  // repeated vertex: no direction to offer
      const double t = std::clamp(((x - a[0]) * ex + (y - a[1]) * ey) / len2, 0.0, 1.0);
      const double dx = a[0] + t * ex - x, dy = a[1] + t * ey - y;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d < best) {
        best = d;
        const double len = std::sqrt(len2);
        dir = {ex / len, ey / len};
      }
    }
  }
  if (direction) *direction = dir;
  return best;
}

}  // namespace clutter
