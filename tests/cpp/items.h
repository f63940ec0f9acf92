#pragma once
// Procedural item meshes (closed or open triangle meshes in the item's frame) for the shape,
// physics and placement tests: boxes, solids of revolution (cylinders, cups, glasses, pencils),
// and L shapes, with their analytic volumes where a test needs them; and the box bodies those
// tests put into a physics world.
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "clutter/library.h"
#include "physics.h"

namespace clutter::test {

// An axis-aligned box from lo to hi, 12 outward triangles, appended to `m`.
inline void addClosedBox(ItemMesh& m, Vec3 lo, Vec3 hi) {
  const Index b = static_cast<Index>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  const Index faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}};
  for (const auto& f : faces) {
    m.triangles.push_back({b + f[0], b + f[1], b + f[2]});
    m.triangles.push_back({b + f[0], b + f[2], b + f[3]});
  }
}

// A closed box of `size` about the origin.
inline ItemMesh closedBox(Vec3 size) {
  ItemMesh m;
  addClosedBox(m, size * -0.5, size * 0.5);
  return m;
}

// A surface of revolution of an n-gon about `axis` (0 X, 1 Y, 2 Z): `profile` is a polyline of
// (radius, height) points, traversed with the material on its right (up the outside, down the
// inside), so the faces point outward. A point of radius 0 is one vertex on the axis. The ends
// are closed only where the profile starts or ends on the axis.
inline ItemMesh lathe(const std::vector<std::pair<double, double>>& profile, int n, int axis = 2) {
  ItemMesh m;
  std::vector<std::vector<Index>> rings;
  const auto put = [&](double r, double h, double angle) {
    const double a = r * std::cos(angle), b = r * std::sin(angle);
    // (a, b, h) in the frame whose third axis is `axis`, kept right-handed.
    Vec3 p = axis == 2 ? Vec3{a, b, h} : (axis == 0 ? Vec3{h, a, b} : Vec3{b, h, a});
    m.vertices.push_back(p);
    return static_cast<Index>(m.vertices.size() - 1);
  };
  for (const auto& [r, h] : profile) {
    std::vector<Index> ring;
    if (r == 0) {
      ring.assign(static_cast<std::size_t>(n), put(0, h, 0));
    } else {
      for (int k = 0; k < n; ++k) ring.push_back(put(r, h, 2 * M_PI * k / n));
    }
    rings.push_back(std::move(ring));
  }
  for (std::size_t i = 0; i + 1 < rings.size(); ++i)
    for (int k = 0; k < n; ++k) {
      const std::size_t k0 = static_cast<std::size_t>(k), k1 = static_cast<std::size_t>((k + 1) % n);
      const Index a0 = rings[i][k0], a1 = rings[i][k1], b0 = rings[i + 1][k0], b1 = rings[i + 1][k1];
      if (a0 != a1) m.triangles.push_back({a0, a1, b1});
      if (b0 != b1) m.triangles.push_back({a0, b1, b0});
    }
  return m;
}

// The mesh moved so that its bounding box's centre is the origin; `size` gets the box.
inline ItemMesh centred(ItemMesh m, Vec3* size = nullptr) {
  Bounds b;
  for (const Vec3& v : m.vertices) b.extend(v);
  const Vec3 c = (b.min + b.max) * 0.5;
  for (Vec3& v : m.vertices) v = v - c;
  if (size) *size = b.max - b.min;
  return m;
}

// Signed volume of a triangle mesh (positive when closed and outward).
inline double signedVolume(const ItemMesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) v += dot(m.vertices[t[0]], cross(m.vertices[t[1]], m.vertices[t[2]])) / 6.0;
  return v;
}

// Area of a regular n-gon of circumradius r.
inline double ngonArea(int n, double r) { return 0.5 * n * r * r * std::sin(2 * M_PI / n); }

// A closed straight n-gon prism (a can, a tumbler's outside) of circumradius r and length h.
inline ItemMesh prism(int n, double r, double h, int axis = 2) {
  return lathe({{0, 0}, {r, 0}, {r, h}, {0, h}}, n, axis);
}

// A tumbler: a closed n-gon cup of outer radius r, height h, walls and floor t thick, open at the top.
inline ItemMesh cup(int n, double r, double h, double t) {
  return lathe({{0, 0}, {r, 0}, {r, h}, {r - t, h}, {r - t, t}, {0, t}}, n);
}

// A glass of zero-thickness walls on a cone and a foot: foot radius rf, a thin stem up to half
// height, then a cone bowl opening to radius r at height h (open).
inline ItemMesh coneFootGlass(int n, double rf, double r, double h) {
  return lathe({{0, 0}, {rf, 0}, {rf, 0.004}, {0.003, 0.008}, {0.003, 0.5 * h}, {r, h}}, n);
}

// An item as the library takes it: the box of its (centred) mesh, hull points = its vertices.
inline ItemShape shapeOf(const ItemMesh& m) {
  Vec3 size;
  const ItemMesh c = centred(m, &size);
  Bounds b;
  for (const Vec3& v : m.vertices) b.extend(v);
  return {size, (b.min + b.max) * 0.5, m.vertices};
}

// A book's half extents, the item most of the physics and placement tests drop.
inline constexpr Vec3 kBook{0.04, 0.04, 0.01};
inline constexpr std::array<bool, 6> kCarriesNothing{false, false, false, false, false, false};

// A box body at `centre`: no hull, a box collider, carrying on the die faces `carries`.
inline Body boxBody(Vec3 centre, Vec3 half, std::array<bool, 6> carries = {true, true, true, true, true, true},
                    Quat rotation = {}) {
  Body b;
  b.box = {centre, rotation, half};
  b.carries = carries;
  return b;
}

// Places `b` where it is, as placed clutter (no settle); returns its id.
inline int freeze(PhysicsWorld& world, const Body& b) {
  SettleResult at;
  at.pose = {b.box.centre, b.box.rotation};
  return world.commit(b, at);
}

// A batch surface query (PhysicsWorld::placedSurfacesBelow, detail::PlacedItems::surfacesBelow),
// called as query(points, top, bottom, heights, carries), asked at the one point (x, y): the
// height found (-infinity: none) and, where there is one, whether it carries.
template <class Query>
double surfaceAt(const Query& query, double x, double y, double top, double bottom, bool* carries = nullptr) {
  const std::vector<std::array<double, 2>> points{{x, y}};
  std::vector<double> heights;
  std::vector<char> carried;
  query(points, top, bottom, heights, carried);
  if (carries && std::isfinite(heights.at(0))) *carries = carried.at(0) != 0;
  return heights.at(0);
}

// The first placed item's surface below (x, y) in `world`, as surfaceAt asks it.
inline double surfaceBelow(const PhysicsWorld& world, double x, double y, double top, double bottom,
                           bool* carries = nullptr) {
  return surfaceAt([&](auto&&... a) { world.placedSurfacesBelow(a...); }, x, y, top, bottom, carries);
}

}  // namespace clutter::test
