#pragma once
// Hand-built meshes with known answers, shared by the C++ tests.
#include <initializer_list>
#include <vector>

#include "clutter/mesh.h"

namespace clutter::test {

// Appends a polygon over existing vertex indices.
inline void addPolygon(PolygonMesh& m, std::initializer_list<Index> corners) {
  m.loopStart.push_back(static_cast<Index>(m.loops.size()));
  m.loopTotal.push_back(static_cast<Index>(corners.size()));
  m.loops.insert(m.loops.end(), corners);
}

// An axis-aligned box as 6 outward quads with 8 shared vertices. Faces: 0 bottom, 1 top, then sides.
inline void addBox(PolygonMesh& m, Vec3 lo, Vec3 hi, bool inward = false) {
  const Index b = static_cast<Index>(m.vertices.size());
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  // Corner ids: bit0 x, bit1 y, bit2 z. Each quad is counter-clockwise seen from outside.
  const Index faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}};
  for (const auto& f : faces) {
    if (inward)
      addPolygon(m, {b + f[3], b + f[2], b + f[1], b + f[0]});
    else
      addPolygon(m, {b + f[0], b + f[1], b + f[2], b + f[3]});
  }
}

inline PolygonMesh box(Vec3 lo, Vec3 hi) {
  PolygonMesh m;
  addBox(m, lo, hi);
  return m;
}

// A square grid of n x n quads in the plane z, spanning [0, size]^2; every quad has its own four
// vertices when `split` is true (as UV seams export them).
inline PolygonMesh grid(int n, double size, double z, bool split) {
  PolygonMesh m;
  const double step = size / n;
  if (!split) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.push_back({i * step, j * step, z});
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (split) {
        const Index b = static_cast<Index>(m.vertices.size());
        m.vertices.push_back({i * step, j * step, z});
        m.vertices.push_back({(i + 1) * step, j * step, z});
        m.vertices.push_back({(i + 1) * step, (j + 1) * step, z});
        m.vertices.push_back({i * step, (j + 1) * step, z});
        addPolygon(m, {b, b + 1, b + 2, b + 3});
      } else {
        const auto at = [&](int x, int y) { return static_cast<Index>(y * (n + 1) + x); };
        addPolygon(m, {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  return m;
}

}  // namespace clutter::test
