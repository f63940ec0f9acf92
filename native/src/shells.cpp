#include "shells.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace clutter {

namespace {

constexpr double kContentsShare = 0.5;  // contents at most this share of the shell's width and depth
constexpr double kWallThinness = 0.1;   // a wall's thickness over its length, at most
// Room trim (baseboards, door frames, sills, rails) stands out of its wall at most this share of
// the wall's height: 11 cm in a 2.7 m room, less than a shallow bookcase or a wall shelf.
constexpr double kTrimDepth = 0.04;
constexpr double kTrimSpan = 0.25;       // a strip along a wall spans at least this share of it,
constexpr double kSkirtingHeight = 0.1;  // unless it is skirting: on the floor, at most this share tall
constexpr double kDoorHeight = 0.6;      // a door or its frame rises at least this share of the wall

// One vertical face of a wall: the plane `axis` = `face`, the room on the side of `inward` (+1 or
// -1), over [lo, hi] along the other horizontal axis and [bottom, top] in height. `slab` is the
// wall's own bounds when it is a slab (something may be set into it), else empty.
struct WallFace {
  int axis;
  double face, inward, lo, hi, bottom, top;
  Bounds slab;
};

double widest(const Bounds& b) { return std::max(b.max.x - b.min.x, b.max.y - b.min.y); }

// Whether `inner` is at most kContentsShare of `outer` along both X and Y.
bool smallBeside(const Bounds& inner, const Bounds& outer) {
  for (int k = 0; k < 2; ++k) {
    const double in = inner.max[k] - inner.min[k], out = outer.max[k] - outer.min[k];
    if (!(in < kContentsShare * out)) return false;
  }
  return true;
}

// Whether `inner` lies within `outer` grown by `tolerance`, over its first `axes` axes (2: in plan).
bool holds(const Bounds& outer, const Bounds& inner, double tolerance, int axes = 3) {
  for (int k = 0; k < axes; ++k)
    if (inner.min[k] < outer.min[k] - tolerance || inner.max[k] > outer.max[k] + tolerance) return false;
  return true;
}

// Whether `b` is trim of the wall face `w`: backed onto it (or set into it), thin and shallow
// beside it, and a strip along much of it, skirting, set into it, or a door's height from the floor.
bool trimOf(const Bounds& b, const WallFace& w, double tolerance) {
  const int k = w.axis, along = 1 - k;
  if (b.min[along] < w.lo - tolerance || b.max[along] > w.hi + tolerance) return false;
  if (b.min.z < w.bottom - tolerance || b.max.z > w.top + tolerance) return false;
  const double nearSide = w.inward > 0 ? b.min[k] : b.max[k], farSide = w.inward > 0 ? b.max[k] : b.min[k];
  const double gap = w.inward * (nearSide - w.face), depth = w.inward * (farSide - w.face);
  if (gap > tolerance) return false;  // stands off the wall
  const double length = b.max[along] - b.min[along], height = b.max.z - b.min.z, wallHeight = w.top - w.bottom;
  if (!(depth <= kTrimDepth * wallHeight && depth <= kWallThinness * std::max(length, height))) return false;
  const bool strip = length >= kTrimSpan * (w.hi - w.lo) ||
                     (b.min.z <= w.bottom + tolerance && height <= kSkirtingHeight * wallHeight);
  const bool door = b.min.z <= w.bottom + tolerance && height >= kDoorHeight * wallHeight;
  bool setIn;
  if (w.slab.empty()) {
    setIn = gap < -tolerance && depth > 0;  // through a wall of no thickness, into the room
  } else {
    setIn = gap < -tolerance;
    for (int a = 0; a < 3; ++a) setIn = setIn && b.max[a] > w.slab.min[a] && b.min[a] < w.slab.max[a];
  }
  return strip || door || setIn;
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

  // Most others lie `inside` object i and are small beside it. Thin ones as long as it along a side
  // (walls, baseboards, rails) count neither way: a room with baseboards is still a room.
  auto holdsMost = [&](std::size_t i, const std::function<bool(const Bounds&)>& inside) {
    std::size_t held = 0, counted = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const Bounds& b = objects[j];
      if (j == i || b.empty()) continue;
      const bool small = smallBeside(b, objects[i]);
      if (!small && std::min(b.max.x - b.min.x, b.max.y - b.min.y) <= kWallThinness * widest(b)) continue;
      ++counted;
      held += inside(b) && small;
    }
    return 2 * held > counted;
  };

  double floorTop = scene.min.z;
  std::vector<std::size_t> floors, enclosures;
  for (std::size_t i = 0; i < n; ++i) {
    const Bounds& s = objects[i];
    if (s.empty()) continue;
    const bool enclosure = holdsMost(i, [&](const Bounds& b) {
      const Vec3 c = b.centre();
      for (int k = 0; k < 3; ++k)
        if (c[k] < s.min[k] - tolerance || c[k] > s.max[k] + tolerance) return false;
      return true;
    });
    // A floor is thin, as a wall is: a lone table with a lamp and a bowl on it holds most others
    // on its top just the same.
    const bool floor =
        s.min.z <= scene.min.z + tolerance && s.max.z - s.min.z <= kWallThinness * widest(s) &&
        holdsMost(i, [&](const Bounds& b) { return b.min.z >= s.max.z - tolerance && holds(s, b, tolerance, 2); });
    shell[i] = enclosure || floor;
    if (enclosure) enclosures.push_back(i);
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
        std::any_of(floors.begin(), floors.end(), [&](std::size_t f) { return holds(s, objects[f], tolerance, 2); });
    if (overFloor &&
        holdsMost(i, [&](const Bounds& b) { return b.max.z <= s.min.z + tolerance && holds(s, b, tolerance, 2); })) {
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
  double medianWidth = INFINITY;  // slabs alone are no room
  if (!widths.empty()) {
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    medianWidth = widths[widths.size() / 2];
  }
  std::vector<WallFace> faces;
  for (std::size_t i = 0; i < n; ++i) {
    if (!slab[i] || widest(objects[i]) < 2 * medianWidth) continue;
    shell[i] = true;
    const Bounds& s = objects[i];
    const int k = s.max.x - s.min.x < s.max.y - s.min.y ? 0 : 1;
    const double inward = scene.centre()[k] > s.centre()[k] ? 1.0 : -1.0;  // the room's side
    faces.push_back({k, inward > 0 ? s.max[k] : s.min[k], inward, s.min[1 - k], s.max[1 - k], s.min.z, s.max.z, s});
  }
  for (std::size_t e : enclosures) {
    const Bounds& s = objects[e];
    for (int k = 0; k < 2; ++k)
      for (double inward : {-1.0, 1.0})
        faces.push_back(
            {k, inward > 0 ? s.min[k] : s.max[k], inward, s.min[1 - k], s.max[1 - k], s.min.z, s.max.z, {}});
  }

  // Room trim: baseboards, door frames, sills, rails. A furniture part that merely looks so (a
  // back panel as its own object) lies inside its carcass's bounds.
  std::vector<bool> trim(n, false);
  for (std::size_t i = 0; i < n; ++i)
    if (!shell[i] && !objects[i].empty())
      trim[i] =
          std::any_of(faces.begin(), faces.end(), [&](const WallFace& w) { return trimOf(objects[i], w, tolerance); });
  for (std::size_t i = 0; i < n; ++i) {
    if (!trim[i]) continue;
    bool part = false;
    for (std::size_t j = 0; j < n && !part; ++j)
      part = j != i && !shell[j] && !trim[j] && !objects[j].empty() && holds(objects[j], objects[i], tolerance);
    shell[i] = !part;
  }
  return shell;
}

}  // namespace clutter
