#include "fixed_clutter.h"

#include <cmath>

#include "clutter/errors.h"
#include "placement.h"

namespace clutter {

namespace {

// The unit quaternion of a rotation matrix given by its columns (Shepperd's method: the largest
// of the four squares first, so no division is by a small number).
Quat quatFromColumns(const Vec3& x, const Vec3& y, const Vec3& z) {
  Quat q;
  const double trace = x.x + y.y + z.z;
  if (trace > 0) {
    const double s = 2 * std::sqrt(1 + trace);
    q = {0.25 * s, (y.z - z.y) / s, (z.x - x.z) / s, (x.y - y.x) / s};
  } else if (x.x > y.y && x.x > z.z) {
    const double s = 2 * std::sqrt(1 + x.x - y.y - z.z);
    q = {(y.z - z.y) / s, 0.25 * s, (y.x + x.y) / s, (z.x + x.z) / s};
  } else if (y.y > z.z) {
    const double s = 2 * std::sqrt(1 + y.y - x.x - z.z);
    q = {(z.x - x.z) / s, (y.x + x.y) / s, 0.25 * s, (z.y + y.z) / s};
  } else {
    const double s = 2 * std::sqrt(1 + z.z - x.x - y.y);
    q = {(x.y - y.x) / s, (z.x + x.z) / s, (z.y + y.z) / s, 0.25 * s};
  }
  return normalizedQuat(q);
}

}  // namespace

std::pair<Body, SettleResult> fixedClutter(const Library& library, const std::string& itemPath,
                                           const std::array<double, 16>& m, const std::string& what) {
  const int item = library.find(itemPath);
  if (item < 0 || !library.isItem(item)) throw InvalidInput(what + ": no such item in the library");
  for (double v : m)
    if (!std::isfinite(v)) throw InvalidInput(what + ": matrix must be finite");
  const Vec3 columns[3] = {{m[0], m[4], m[8]}, {m[1], m[5], m[9]}, {m[2], m[6], m[10]}};
  const double scale = length(columns[0]);
  // A Blender matrix_world is float32: 1e-4 of the scale is well above its rounding.
  const double slack = 1e-4 * scale, square = slack * scale;
  const bool uniform =
      m[12] == 0 && m[13] == 0 && m[14] == 0 && m[15] == 1 && scale > 0 &&
      std::fabs(length(columns[1]) - scale) <= slack && std::fabs(length(columns[2]) - scale) <= slack &&
      std::fabs(dot(columns[0], columns[1])) <= square && std::fabs(dot(columns[1], columns[2])) <= square &&
      std::fabs(dot(columns[0], columns[2])) <= square && dot(cross(columns[0], columns[1]), columns[2]) > 0;
  if (!uniform) throw InvalidInput(what + ": matrix must be a rotation times a uniform scale, then a translation");
  const Quat q = quatFromColumns(columns[0] * (1 / scale), columns[1] * (1 / scale), columns[2] * (1 / scale));
  const ItemBody body = itemBody(library, item, scale);
  Body spawn;
  // The inverse of the job's origin matrix: the box centre is the origin plus R * offset * scale.
  spawn.box = {Vec3{m[3], m[7], m[11]} + q.rotate(library.shape(item).centreOffset * scale), q, body.halfExtents};
  spawn.hull = body.hull;
  spawn.collider = body.collider;
  spawn.carries = body.carries;
  SettleResult settled;
  settled.pose = {spawn.box.centre, q};
  settled.rested = true;
  return {std::move(spawn), std::move(settled)};
}

}  // namespace clutter
