#pragma once
// Convex hulls of small point sets, for positional conformity and item collision shapes.
#include <array>
#include <memory>
#include <vector>

#include "clutter/geometry.h"

namespace clutter {

// Volume of the convex hull of `points` (0 for fewer than 4 or coplanar points).
double convexHullVolume(const std::vector<Vec3>& points);

// The volume of the hull of fixed points and a few more, from a hull of the fixed ones built
// once: positional conformity hulls a batch's corners with each candidate's, a thousand times a
// search. Points are snapped to a grid over `domain`; the fixed ones must lie in it (else
// InvalidInput), and more points that do not are hulled with them anew. Copies share the hull.
class GrowingHull {
 public:
  GrowingHull(const std::vector<Vec3>& points, const Bounds& domain);
  double volumeWith(const std::vector<Vec3>& more) const;

 private:
  struct Impl;
  bool inside(const Vec3& p) const;
  std::shared_ptr<const Impl> impl_;
};

// The hull's vertices (a subset of `points`) and outward triangles indexing into that subset.
struct ConvexHull {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};
// Throws InvalidInput when the points span no volume.
ConvexHull convexHull(const std::vector<Vec3>& points);

// The 2D convex hull of points (x, y), counter-clockwise, collinear points dropped; fewer than 3
// corners when the points span no area. Throws InvalidInput for a non-finite point.
std::vector<std::array<double, 2>> convexHull2D(std::vector<std::array<double, 2>> points);
// Whether p lies in the closed convex hull of points (x, y): inside or on its boundary, which
// for points on one line is the segment between the outermost. Exact for small integers.
bool convexHullContains2D(std::vector<std::array<double, 2>> points, const std::array<double, 2>& p);
// Signed distance from p to the boundary of the convex hull of points (x, y), positive inside;
// 0 for a hull of no area.
double convexHullMargin2D(const std::vector<std::array<double, 2>>& points, const std::array<double, 2>& p);
// How far p lies inside the span of points (x, y) along the horizontal part of `axis`: a round
// item resting on a line rests when its centre is well within it. 0 when the axis is tilted more
// than about 11 degrees from level.
double lineMargin2D(const std::vector<std::array<double, 2>>& points, const std::array<double, 2>& p, const Vec3& axis);
// Area of the 2D convex hull of points (x, y).
double convexHullArea2D(const std::vector<std::array<double, 2>>& points);
// Whether two convex polygons (x, y) overlap by more than a touch along an edge or a corner.
bool convexPolygonsOverlap2D(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b);

}  // namespace clutter
