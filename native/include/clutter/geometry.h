#pragma once
// Small vector maths shared by the core.
#include <array>
#include <cmath>
#include <utility>

namespace clutter {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) {
  const double l = length(a);
  return l > 0 ? a / l : Vec3{};
}
inline Vec3 minComponents(const Vec3& a, const Vec3& b) {
  return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)};
}
inline Vec3 maxComponents(const Vec3& a, const Vec3& b) {
  return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)};
}

constexpr Vec3 kWorldUp{0, 0, 1};

// The unit vector of axis 0 (X), 1 (Y) or 2 (Z).
inline Vec3 unitAxis(int axis) { return axis == 0 ? Vec3{1, 0, 0} : (axis == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1}); }
// The axis (0, 1, 2) of the largest component of v (half extents: an item's longest axis).
inline int largestAxis(const Vec3& v) { return v.x >= v.y && v.x >= v.z ? 0 : (v.y >= v.z ? 1 : 2); }
// v's components, smallest first (a box's sides: its thickness, middle side and length).
inline std::array<double, 3> sortedComponents(const Vec3& v) {
  std::array<double, 3> d{v.x, v.y, v.z};
  if (d[0] > d[1]) std::swap(d[0], d[1]);
  if (d[1] > d[2]) std::swap(d[1], d[2]);
  if (d[0] > d[1]) std::swap(d[0], d[1]);
  return d;
}

struct Bounds {
  Vec3 min{INFINITY, INFINITY, INFINITY};
  Vec3 max{-INFINITY, -INFINITY, -INFINITY};
  void extend(const Vec3& p) {
    min = minComponents(min, p);
    max = maxComponents(max, p);
  }
  void extend(const Bounds& b) {
    min = minComponents(min, b.min);
    max = maxComponents(max, b.max);
  }
  bool empty() const { return min.x > max.x; }
  Vec3 centre() const { return (min + max) * 0.5; }
  double diagonal() const { return empty() ? 0.0 : length(max - min); }
};

}  // namespace clutter
