#include "clutter/shells.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace clutter {

namespace {

constexpr double kContentsShare = 0.5;  // contents at most this share of the shell's width and depth
constexpr double kWallThinness = 0.1;   // a wall's thickness over its length, at most

double widest(const Bounds& b) { return std::max(b.max.x - b.min.x, b.max.y - b.min.y); }

// Whether `inner` is at most kContentsShare of `outer` along both X and Y.
bool smallBeside(const Bounds& inner, const Bounds& outer) {
  for (int k = 0; k < 2; ++k) {
    const double in = inner.max[k] - inner.min[k], out = outer.max[k] - outer.min[k];
    if (!(in < kContentsShare * out)) return false;
  }
  return true;
}

bool holdsXY(const Bounds& outer, const Bounds& inner, double tolerance) {
  for (int k = 0; k < 2; ++k)
    if (inner.min[k] < outer.min[k] - tolerance || inner.max[k] > outer.max[k] + tolerance) return false;
  return true;
}

}  // namespace

std::vector<bool> findRoomShells(const std::vector<Bounds>& objects, double tolerance) {
  const std::size_t n = objects.size();
  std::vector<bool> shell(n, false);
  std::size_t present = 0;
  Bounds scene;
  for (const Bounds& b : objects)
    if (!b.empty()) {
      ++present;
      scene.extend(b);
    }
  if (present < 2) return shell;  // a lone object is furniture

  // Most others lie `inside` object i and are small beside it.
  auto holdsMost = [&](std::size_t i, const std::function<bool(const Bounds&)>& inside) {
    std::size_t held = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && !objects[j].empty() && inside(objects[j]) && smallBeside(objects[j], objects[i])) ++held;
    return 2 * held > present - 1;
  };

  double floorTop = scene.min.z;
  std::vector<std::size_t> floors;
  for (std::size_t i = 0; i < n; ++i) {
    const Bounds& s = objects[i];
    if (s.empty()) continue;
    const bool enclosure = holdsMost(i, [&](const Bounds& b) {
      const Vec3 c = b.centre();
      for (int k = 0; k < 3; ++k)
        if (c[k] < s.min[k] - tolerance || c[k] > s.max[k] + tolerance) return false;
      return true;
    });
    const bool floor = s.min.z <= scene.min.z + tolerance && holdsMost(i, [&](const Bounds& b) {
                         return b.min.z >= s.max.z - tolerance && holdsXY(s, b, tolerance);
                       });
    shell[i] = enclosure || floor;
    if (floor) {
      floors.push_back(i);
      floorTop = std::max(floorTop, s.max.z);
    }
  }

  double ceilingBottom = scene.max.z;
  for (std::size_t i = 0; i < n; ++i) {
    const Bounds& s = objects[i];
    if (s.empty() || shell[i]) continue;
    const bool overFloor =
        std::any_of(floors.begin(), floors.end(), [&](std::size_t f) { return holdsXY(s, objects[f], tolerance); });
    if (overFloor &&
        holdsMost(i, [&](const Bounds& b) { return b.max.z <= s.min.z + tolerance && holdsXY(s, b, tolerance); })) {
      shell[i] = true;
      ceilingBottom = std::min(ceilingBottom, s.min.z);
    }
  }

  // Walls: thin slabs from the floor to the ceiling, long beside the furniture.
  std::vector<bool> slab(n, false);
  std::vector<double> widths;
  for (std::size_t i = 0; i < n; ++i) {
    const Bounds& s = objects[i];
    if (s.empty() || shell[i]) continue;
    const double thickness = std::min(s.max.x - s.min.x, s.max.y - s.min.y);
    slab[i] = thickness <= kWallThinness * widest(s) && s.min.z <= floorTop + tolerance &&
              s.max.z >= ceilingBottom - tolerance;
    if (!slab[i]) widths.push_back(widest(s));
  }
  if (widths.empty()) return shell;
  std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
  const double medianWidth = widths[widths.size() / 2];
  for (std::size_t i = 0; i < n; ++i)
    if (slab[i] && widest(objects[i]) >= 2 * medianWidth) shell[i] = true;
  return shell;
}

}  // namespace clutter
