#include "clutter/shape.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "clutter/errors.h"
#include "clutter/pose.h"
#include "hull.h"

namespace clutter {

namespace {

constexpr int kCoverGrid = 16;  // cells a side over a footprint
// A round item's ends, within 2% of its length, reach this share of its radius for a cylinder.
// Measured: a tumbler 0.94 and 1.0; a jar 0.73 (its foot), a can 0.80 and 0.42 (its rims), a
// fruit bowl 0.88 and 0.85, a wine glass 0.86 and 0.65: their hulls say how they stand.
constexpr double kMinEnclosed = 0.01;  // of the hull's volume, for a mesh's own volume centre
constexpr double kEndBand = 0.02, kEndWidth = 0.9;
constexpr double kFlatCosine = 0.94;  // a face within 20 degrees of the side's direction
// and this near the top: 2% of the item's largest extent, at most 3 mm (library units are metres
// for real models). 1 cm let a keyboard's stepped rows of keys pass as a flat top, and a tray
// on them floated 4 mm over the keys.
constexpr double kFlatBand = 0.02, kFlatBandMax = 0.003;

// The volume centre of a mesh (or a hull) by signed tetrahedra from its vertices' mean, as
// Blender's "origin to centre of volume" finds it, which is where the judge's Bullet puts the
// mass; nullopt when it encloses no more than `kMinEnclosed` of `hullVolume` (a lone sheet).
std::optional<Vec3> meshCentroid(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
                                 double hullVolume) {
  if (vertices.empty() || triangles.empty()) return std::nullopt;
  Vec3 apex;
  for (const Vec3& v : vertices) apex = apex + v;
  apex = apex * (1.0 / static_cast<double>(vertices.size()));
  Vec3 sum;
  double volume = 0;
  for (const Triangle& t : triangles) {
    const Vec3 a = vertices[t[0]] - apex, b = vertices[t[1]] - apex, c = vertices[t[2]] - apex;
    const double v = dot(a, cross(b, c)) / 6.0;
    sum = sum + (a + b + c) * (v / 4.0);
    volume += v;
  }
  if (!(std::fabs(volume) > kMinEnclosed * hullVolume)) return std::nullopt;
  return apex + sum * (1.0 / volume);
}

double signedArea(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

// Share of the footprint of side (axis, sign) covered by triangles that face that way at the top.
double topCover(const Vec3& size, const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles, int axis,
                double sign) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double top = 0.5 * size[axis],
               band = std::min(kFlatBandMax, kFlatBand * std::max(size.x, std::max(size.y, size.z)));
  std::vector<char> covered(kCoverGrid * kCoverGrid, 0);
  const double cu = size[u] / kCoverGrid, cv = size[v] / kCoverGrid;
  for (const Triangle& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    const Vec3 n = cross(b - a, c - a);
    const double len = length(n);
    if (!(len > 0) || sign * n[axis] < kFlatCosine * len) continue;
    if (std::min({sign * a[axis], sign * b[axis], sign * c[axis]}) < top - band) continue;
    const double lo[2] = {std::min({a[u], b[u], c[u]}), std::min({a[v], b[v], c[v]})};
    const double hi[2] = {std::max({a[u], b[u], c[u]}), std::max({a[v], b[v], c[v]})};
    const auto cell = [](double x, double origin, double step) {
      return std::clamp(static_cast<int>(std::floor((x - origin) / step)), 0, kCoverGrid - 1);
    };
    const double area = signedArea(a[u], a[v], b[u], b[v], c[u], c[v]);
    for (int i = cell(lo[0], -0.5 * size[u], cu); i <= cell(hi[0], -0.5 * size[u], cu); ++i)
      for (int j = cell(lo[1], -0.5 * size[v], cv); j <= cell(hi[1], -0.5 * size[v], cv); ++j) {
        const double x = -0.5 * size[u] + (i + 0.5) * cu, y = -0.5 * size[v] + (j + 0.5) * cv;
        const double s0 = signedArea(a[u], a[v], b[u], b[v], x, y), s1 = signedArea(b[u], b[v], c[u], c[v], x, y),
                     s2 = signedArea(c[u], c[v], a[u], a[v], x, y);
        if (area > 0 ? (s0 >= 0 && s1 >= 0 && s2 >= 0) : (s0 <= 0 && s1 <= 0 && s2 <= 0))
          covered[static_cast<std::size_t>(i * kCoverGrid + j)] = 1;
      }
  }
  return static_cast<double>(std::count(covered.begin(), covered.end(), 1)) / (kCoverGrid * kCoverGrid);
}

// Per die face (see dieFaceRotation), the item axis that points up: 0 +Z, 1 -Z, 2 +X, 3 -X, 4 +Y, 5 -Y.
constexpr int kFaceAxis[6] = {2, 2, 0, 0, 1, 1};

// Small steps, so that it does not roll over a low ridge that it would rest behind: whether such
// a rest survives a tilt is for the placement rules to judge.
constexpr double kFirstRoll = 0.5 * M_PI / 180, kLastRoll = 0.01 * M_PI / 180;

// How far the points reach along `down`: where the level lies under them.
double lowest(const std::vector<Vec3>& points, const Vec3& down) {
  double low = -INFINITY;
  for (const Vec3& p : points) low = std::max(low, dot(p, down));
  return low;
}

// Two unit directions square to `down` and to each other.
void across(const Vec3& down, Vec3& e1, Vec3& e2) {
  e1 = normalized(cross(down, std::fabs(down.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  e2 = cross(down, e1);
}

// Rolls `down` (a unit direction in the item's frame) to a local least height of the centre of
// mass over the level: steps about the current direction, taking the lowest, and halving the
// step when none is lower.
Vec3 rollToRest(const std::vector<Vec3>& points, const Vec3& centre, Vec3 down) {
  double height = lowest(points, down) - dot(centre, down);
  for (double step = kFirstRoll; step >= kLastRoll;) {
    Vec3 t1, t2;
    across(down, t1, t2);
    Vec3 best = down;
    double least = height;
    for (int k = 0; k < 8; ++k) {
      const double a = k * M_PI / 4;
      const Vec3 d = normalized(down * std::cos(step) + (t1 * std::cos(a) + t2 * std::sin(a)) * std::sin(step));
      const double h = lowest(points, d) - dot(centre, d);
      if (h < least - 1e-12) least = h, best = d;
    }
    if (least < height) {
      down = best, height = least;
    } else {
      step *= 0.5;
    }
  }
  return down;
}

// Per die face, where `points` (the collider's corners) come to rest on a level: see FaceRest.
std::array<FaceRest, 6> faceRests(const std::vector<Vec3>& points, const Collider& collider) {
  std::array<FaceRest, 6> rests;
  for (int face = 0; face < 6; ++face) {
    const Vec3 start = unitAxis(kFaceAxis[face]) * (face % 2 == 0 ? -1.0 : 1.0);  // its opposite down
    const Vec3 down = rollToRest(points, collider.massCentre, start);
    Vec3 e1, e2;
    across(down, e1, e2);
    const double low = lowest(points, down);
    std::vector<std::array<double, 2>> base;
    for (const Vec3& p : points)
      if (dot(p, down) > low - kRestBand) base.push_back({dot(p, e1), dot(p, e2)});
    const std::array<double, 2> centre{dot(collider.massCentre, e1), dot(collider.massCentre, e2)};
    FaceRest& r = rests[static_cast<std::size_t>(face)];
    r.tilt = std::acos(std::clamp(dot(down, start), -1.0, 1.0));
    r.inside = convexHullMargin2D(base, centre);
    r.height = low - dot(collider.massCentre, down);
    if (collider.mayLie) {
      const Vec3 axis = unitAxis(collider.axis);
      r.lying = lineMargin2D(base, centre, {dot(axis, e1), dot(axis, e2), dot(axis, down)});
    }
  }
  return rests;
}

// The rests of the item's box: for an item without a hull, or with a box for its collider.
std::array<FaceRest, 6> boxRests(const Vec3& size, const Collider& collider) {
  const std::array<Vec3, 8> c = OrientedBox{{}, Quat{}, size * 0.5}.corners();
  return faceRests({c.begin(), c.end()}, collider);
}

}  // namespace

int faceUp(const Vec3& localUp) {
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(localUp[i]) > std::fabs(localUp[axis])) axis = i;
  static const int faces[3][2] = {{2, 3}, {4, 5}, {0, 1}};  // (+, -) per axis
  return faces[axis][localUp[axis] >= 0 ? 0 : 1];
}

ShapeFacts measureShape(const Vec3& size, const std::vector<Vec3>& hullPoints, const std::vector<Vec3>& meshVertices,
                        const std::vector<Triangle>& meshTriangles) {
  ShapeFacts facts;
  for (int face = 0; face < 6; ++face) {
    const int axis = kFaceAxis[face];
    const double up = face % 2 == 0 ? 1.0 : -1.0;
    std::vector<Vec3> base;
    for (const Vec3& v : meshVertices)
      if (up * v[axis] + 0.5 * size[axis] <= kBaseVertexBand * size[axis]) base.push_back(v);
    const std::size_t stride = (base.size() + kMaxBaseVertices - 1) / kMaxBaseVertices;
    for (std::size_t i = 0; i < base.size(); i += std::max<std::size_t>(stride, 1))
      facts.baseVertices[static_cast<std::size_t>(face)].push_back(base[i]);
  }
  ConvexHull hull;
  try {
    if (hullPoints.size() >= 4) hull = convexHull(hullPoints);
  } catch (const InvalidInput&) {
    hull = {};  // a flat item's points span no volume
  }
  // Without a hull, or with a flat one, its box is its shape.
  if (hull.vertices.empty()) {
    facts.rests = boxRests(size, facts.collider);
    return facts;
  }
  const double boxVolume = size.x * size.y * size.z;
  const double hullVolume = convexHullVolume(hull.vertices);
  facts.hullFill = boxVolume > 0 ? std::min(1.0, hullVolume / boxVolume) : 1.0;
  std::vector<Triangle> hullTriangles;
  for (const auto& t : hull.triangles)
    hullTriangles.push_back({static_cast<Index>(t[0]), static_cast<Index>(t[1]), static_cast<Index>(t[2])});
  facts.collider.massCentre = meshCentroid(meshVertices, meshTriangles, hullVolume)
                                  .value_or(meshCentroid(hull.vertices, hullTriangles, 0).value_or(Vec3{}));
  // Round about an axis: the hull nearly fills the cylinder round it. Such an item may lie on
  // its side when long; its collider is that cylinder only where it is as wide at both ends.
  double bestFill = kCylinderFill;
  bool cylinder = false;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    if (std::min(size[u], size[v]) < kRoundness * std::max(size[u], size[v])) continue;
    double radius = 0;
    for (const Vec3& p : hull.vertices) radius = std::max(radius, std::hypot(p[u], p[v]));
    // Round: no corner reaches beyond the circle through the sides (a square's reach 41% more).
    if (radius > (2 - kRoundness) * 0.5 * std::max(size[u], size[v])) continue;
    const double fill = hullVolume / (M_PI * radius * radius * size[axis]);
    if (fill < bestFill) continue;
    bestFill = fill;
    double ends[2] = {0, 0};
    for (const Vec3& p : hull.vertices)
      if (std::fabs(p[axis]) > (0.5 - kEndBand) * size[axis])
        ends[p[axis] > 0] = std::max(ends[p[axis] > 0], std::hypot(p[u], p[v]));
    cylinder = std::min(ends[0], ends[1]) >= kEndWidth * radius;
    facts.collider.axis = axis;
    facts.collider.radius = radius;
    facts.collider.mayLie = size[axis] >= kLyingLength * 2 * radius;
  }
  facts.collider.kind =
      facts.hullFill >= kBoxFill ? ColliderKind::Box : (cylinder ? ColliderKind::Cylinder : ColliderKind::Hull);
  // Which sides are flat: the mesh's own faces where it has them, else its hull's.
  const bool meshed = !meshTriangles.empty();
  for (int face = 0; face < 6; ++face) {
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    facts.topCover[static_cast<std::size_t>(face)] =
        meshed ? topCover(size, meshVertices, meshTriangles, kFaceAxis[face], sign)
               : topCover(size, hull.vertices, hullTriangles, kFaceAxis[face], sign);
  }
  for (int face = 0; face < 6; ++face) {
    const int up = kFaceAxis[face], opposite = face % 2 == 0 ? face + 1 : face - 1;
    facts.carries[static_cast<std::size_t>(face)] = facts.topCover[static_cast<std::size_t>(face)] >= kCarryCover &&
                                                    facts.topCover[static_cast<std::size_t>(opposite)] >= kCarryCover &&
                                                    size[up] <= std::min(size[(up + 1) % 3], size[(up + 2) % 3]);
  }
  // On its hull even where its collider is its box: a book's box stands flat on its spine, where
  // its hull, which the judge's Bullet and the world see, rolls off a rounded ridge. Over seeds 1-6
  // of the shared room at 150, 4 of the 5 books that Bullet tilted stood so.
  facts.rests = faceRests(hull.vertices, facts.collider);
  return facts;
}

}  // namespace clutter
