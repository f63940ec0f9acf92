#pragma once
// Rotations, poses and oriented boxes of clutter items.
#include <array>
#include <cmath>

#include "clutter/geometry.h"

namespace clutter {

// Unit quaternion (w, x, y, z).
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;

  static Quat fromAxisAngle(const Vec3& axis, double radians) {
    const Vec3 a = normalized(axis);
    const double s = std::sin(0.5 * radians);
    return {std::cos(0.5 * radians), a.x * s, a.y * s, a.z * s};
  }
  Quat operator*(const Quat& o) const {
    return {w * o.w - x * o.x - y * o.y - z * o.z, w * o.x + x * o.w + y * o.z - z * o.y,
            w * o.y - x * o.z + y * o.w + z * o.x, w * o.z + x * o.y - y * o.x + z * o.w};
  }
  Quat conjugate() const { return {w, -x, -y, -z}; }
  Vec3 rotate(const Vec3& v) const {
    const Vec3 u{x, y, z};
    const Vec3 t = cross(u, v) * 2.0;
    return v + t * w + cross(u, t);
  }
  // Angle of the rotation between this and o, in [0, pi].
  double angleTo(const Quat& o) const {
    const double d = std::fabs(w * o.w + x * o.x + y * o.y + z * o.z);
    return 2.0 * std::acos(std::fmin(1.0, d));
  }
};

inline Quat normalizedQuat(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return n > 0 ? Quat{q.w / n, q.x / n, q.y / n, q.z / n} : Quat{};
}

// The world pose of an item: where its bounding box's centre is, and how it is turned.
struct Pose {
  Vec3 position;
  Quat rotation;
};

struct OrientedBox {
  Vec3 centre;
  Quat rotation;
  Vec3 halfExtents;

  Vec3 axis(int i) const { return rotation.rotate(i == 0 ? Vec3{1, 0, 0} : (i == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1})); }
  std::array<Vec3, 8> corners() const {
    std::array<Vec3, 8> c;
    for (int i = 0; i < 8; ++i) {
      const Vec3 local{(i & 1) ? halfExtents.x : -halfExtents.x, (i & 2) ? halfExtents.y : -halfExtents.y,
                       (i & 4) ? halfExtents.z : -halfExtents.z};
      c[static_cast<std::size_t>(i)] = centre + rotation.rotate(local);
    }
    return c;
  }
  double volume() const { return 8.0 * halfExtents.x * halfExtents.y * halfExtents.z; }
  // The box axis nearest world up (its footprint lies across the other two).
  int verticalAxis() const {
    int vertical = 0;
    for (int i = 1; i < 3; ++i)
      if (std::fabs(axis(i).z) > std::fabs(axis(vertical).z)) vertical = i;
    return vertical;
  }
};

// The rotation that puts die face `face` up: 0 +Z (as modelled), 1 -Z, 2 +X, 3 -X, 4 +Y, 5 -Y,
// meaning the item's local axis of that name ends up pointing along world +Z.
Quat dieFaceRotation(int face);

}  // namespace clutter
