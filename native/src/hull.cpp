#include "clutter/hull.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "clutter/errors.h"

namespace clutter {

namespace {

// Relative tolerance: a point nearer a face's plane than this times the set's extent counts as on it.
constexpr double kRelativeEpsilon = 1e-10;

struct Face {
  int v[3];
  Vec3 normal;  // unit, outward
  double offset = 0;
  bool alive = true;
};

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

void checkFinite(const std::vector<Vec3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
      throw InvalidInput("hull point " + std::to_string(i) + " has a NaN or infinite coordinate");
}

// Incremental hull: a starting tetrahedron from extreme points, then each point outside the
// current hull replaces the faces it sees (a connected patch, found by flooding from the face it
// is farthest above) with a fan from their horizon. Works on coordinates centred on the
// bounding box so that the tolerance is relative to the set, not to its distance from the origin.
class HullBuilder {
 public:
  explicit HullBuilder(const std::vector<Vec3>& input) {
    Bounds b;
    for (const Vec3& p : input) b.extend(p);
    const Vec3 centre = b.centre();
    points_.reserve(input.size());
    for (const Vec3& p : input) points_.push_back(p - centre);
    eps_ = kRelativeEpsilon * b.diagonal();
  }

  // False when the points span no volume.
  bool build() {
    if (points_.size() < 4 || !(eps_ > 0)) return false;
    if (!startTetrahedron()) return false;
    for (int i = 0; i < static_cast<int>(points_.size()); ++i) addPoint(i);
    return true;
  }

  double volume() const {
    double sixfold = 0;
    for (const Face& f : faces_)
      if (f.alive) {
        const Vec3 &a = points_[static_cast<std::size_t>(f.v[0])], &b = points_[static_cast<std::size_t>(f.v[1])],
                   &c = points_[static_cast<std::size_t>(f.v[2])];
        sixfold += dot(a, cross(b, c));
      }
    return std::max(0.0, sixfold / 6.0);
  }

  ConvexHull result(const std::vector<Vec3>& input) const {
    ConvexHull hull;
    std::vector<int> remap(points_.size(), -1);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        int& r = remap[static_cast<std::size_t>(f.v[k])];
        if (r < 0) {
          r = static_cast<int>(hull.vertices.size());
          hull.vertices.push_back(input[static_cast<std::size_t>(f.v[k])]);
        }
        t[static_cast<std::size_t>(k)] = r;
      }
      hull.triangles.push_back(t);
    }
    return hull;
  }

 private:
  const Vec3& p(int i) const { return points_[static_cast<std::size_t>(i)]; }

  bool startTetrahedron() {
    // The two extremes along the widest axis, then the point farthest from their line, then the
    // point farthest from that plane.
    const int n = static_cast<int>(points_.size());
    int axis = 0;
    {
      Bounds b;
      for (const Vec3& q : points_) b.extend(q);
      const Vec3 e = b.max - b.min;
      if (e.y > e[axis]) axis = 1;
      if (e.z > e[axis]) axis = 2;
    }
    int i0 = 0, i1 = 0;
    for (int i = 1; i < n; ++i) {
      if (p(i)[axis] < p(i0)[axis]) i0 = i;
      if (p(i)[axis] > p(i1)[axis]) i1 = i;
    }
    const Vec3 dir = normalized(p(i1) - p(i0));
    if (!(length(p(i1) - p(i0)) > eps_)) return false;
    int i2 = -1;
    double best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = length(cross(p(i) - p(i0), dir));
      if (d > best) best = d, i2 = i;
    }
    if (i2 < 0) return false;
    const Vec3 normal = normalized(cross(p(i1) - p(i0), p(i2) - p(i0)));
    int i3 = -1;
    best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = std::fabs(dot(p(i) - p(i0), normal));
      if (d > best) best = d, i3 = i;
    }
    if (i3 < 0) return false;
    if (dot(p(i3) - p(i0), normal) > 0) std::swap(i1, i2);  // keep (i0, i1, i2) facing away from i3
    addFace(i0, i1, i2);
    addFace(i0, i3, i1);
    addFace(i1, i3, i2);
    addFace(i2, i3, i0);
    return true;
  }

  void addFace(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.normal = normalized(cross(p(b) - p(a), p(c) - p(a)));
    f.offset = dot(f.normal, p(a));
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(f);
    aliveIds_.push_back(id);
    for (int k = 0; k < 3; ++k) edges_[edgeKey(f.v[k], f.v[(k + 1) % 3])] = id;
  }

  double distance(const Face& f, int i) const { return dot(f.normal, p(i)) - f.offset; }

  void addPoint(int i) {
    int start = -1;
    double farthest = eps_;
    std::size_t kept = 0;  // drops dead faces from the scan list as it goes
    for (std::size_t j = 0; j < aliveIds_.size(); ++j) {
      const int f = aliveIds_[j];
      const Face& face = faces_[static_cast<std::size_t>(f)];
      if (!face.alive) continue;
      aliveIds_[kept++] = f;
      const double d = distance(face, i);
      if (d > farthest) farthest = d, start = f;
    }
    aliveIds_.resize(kept);
    if (start < 0) return;  // inside, or on the surface within tolerance
    // Flood the visible patch; `visibleMark_` holds the point index that marked each face.
    visibleMark_.resize(faces_.size(), -1);
    std::vector<int> visible{start}, stack{start};
    visibleMark_[static_cast<std::size_t>(start)] = i;
    while (!stack.empty()) {
      const Face& f = faces_[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int n = neighbour(f.v[k], f.v[(k + 1) % 3]);
        if (n < 0 || visibleMark_[static_cast<std::size_t>(n)] == i) continue;
        if (distance(faces_[static_cast<std::size_t>(n)], i) > eps_) {
          visibleMark_[static_cast<std::size_t>(n)] = i;
          visible.push_back(n);
          stack.push_back(n);
        }
      }
    }
    std::vector<std::array<int, 2>> horizon;
    for (int v : visible) {
      const Face& f = faces_[static_cast<std::size_t>(v)];
      for (int k = 0; k < 3; ++k) {
        const int a = f.v[k], b = f.v[(k + 1) % 3];
        const int n = neighbour(a, b);
        if (n < 0 || visibleMark_[static_cast<std::size_t>(n)] != i) horizon.push_back({a, b});
      }
    }
    for (int v : visible) {
      Face& f = faces_[static_cast<std::size_t>(v)];
      f.alive = false;
      for (int k = 0; k < 3; ++k) edges_.erase(edgeKey(f.v[k], f.v[(k + 1) % 3]));
    }
    for (const auto& e : horizon) addFace(e[0], e[1], i);
  }

  int neighbour(int a, int b) const {
    const auto it = edges_.find(edgeKey(b, a));
    return it == edges_.end() ? -1 : it->second;
  }

  std::vector<Vec3> points_;
  double eps_ = 0;
  std::vector<Face> faces_;
  std::vector<int> visibleMark_;
  std::vector<int> aliveIds_;  // a superset of the live faces, compacted by each scan
  std::unordered_map<std::uint64_t, int> edges_;  // directed edge -> the face it bounds
};

double cross2(const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

}  // namespace

double convexHullVolume(const std::vector<Vec3>& points) {
  checkFinite(points);
  HullBuilder builder(points);
  return builder.build() ? builder.volume() : 0.0;
}

ConvexHull convexHull(const std::vector<Vec3>& points) {
  checkFinite(points);
  HullBuilder builder(points);
  if (!builder.build())
    throw InvalidInput("the " + std::to_string(points.size()) +
                       " hull points span no volume (fewer than 4, or all coplanar)");
  return builder.result(points);
}

double convexHullArea2D(const std::vector<std::array<double, 2>>& input) {
  for (std::size_t i = 0; i < input.size(); ++i)
    if (!std::isfinite(input[i][0]) || !std::isfinite(input[i][1]))
      throw InvalidInput("2D hull point " + std::to_string(i) + " has a NaN or infinite coordinate");
  if (input.size() < 3) return 0.0;
  // Andrew's monotone chain; collinear points are dropped, so the area needs no tolerance.
  std::vector<std::array<double, 2>> pts = input;
  std::sort(pts.begin(), pts.end());
  std::vector<std::array<double, 2>> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross2(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  double twice = 0;
  for (std::size_t i = 0; i + 1 < k; ++i) twice += hull[i][0] * hull[i + 1][1] - hull[i + 1][0] * hull[i][1];
  return std::max(0.0, 0.5 * twice);
}

}  // namespace clutter
