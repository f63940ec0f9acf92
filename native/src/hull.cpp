#include "hull.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "clutter/errors.h"

namespace clutter {

namespace {

// A point nearer the hull than this times the set's extent is taken to be on it (and skipped).
constexpr double kRelativeEpsilon = 1e-10;
// Points are snapped to an integer grid of 2^40 steps over the widest extent (a relative error of
// 1e-12), where orientation tests are exact in 128-bit integers: |differences| <= 2^40, so a
// normal's components stay below 2^82 and an orientation below 2^124.
constexpr double kGridSteps = 1099511627776.0;  // 2^40

__extension__ using Int128 = __int128;

struct IPoint {
  std::int64_t x, y, z;
};

struct Face {
  int v[3];
  Int128 n[3];  // exact (unnormalised) normal of the snapped corners
  Vec3 unit;    // the same, rounded and normalised, for distances
  double offset = 0;
  bool alive = true;
};

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Directed edge -> the face it bounds: open addressing with linear probing. The hull of a few
// dozen points adds and drops edges many thousands of times a second; a node-based map spent
// most of that in the allocator.
class EdgeTable {
 public:
  void set(std::uint64_t key, int face) {
    if (2 * (used_ + 1) > keys_.size()) grow();
    std::size_t i = slot(key);
    for (; keys_[i] != kEmpty; i = (i + 1) & mask_)
      if (keys_[i] == key) {
        faces_[i] = face;
        return;
      }
    keys_[i] = key;
    faces_[i] = face;
    ++used_;
  }
  // The face, or -1.
  int find(std::uint64_t key) const {
    if (keys_.empty()) return -1;
    for (std::size_t i = slot(key); keys_[i] != kEmpty; i = (i + 1) & mask_)
      if (keys_[i] == key) return faces_[i];
    return -1;
  }
  // Erased edges keep their slot, marked by face -1, so that probes pass over them.
  void erase(std::uint64_t key) {
    if (keys_.empty()) return;
    for (std::size_t i = slot(key); keys_[i] != kEmpty; i = (i + 1) & mask_)
      if (keys_[i] == key) {
        faces_[i] = -1;
        return;
      }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  void grow() {
    std::vector<std::uint64_t> keys;
    std::vector<int> faces;
    keys.swap(keys_);
    faces.swap(faces_);
    std::size_t live = 0;
    for (int f : faces) live += f >= 0;
    const std::size_t size = std::max<std::size_t>(64, 4 * (live + 1) <= keys.size() ? keys.size() : 2 * keys.size());
    keys_.assign(size, kEmpty);
    faces_.assign(size, -1);
    mask_ = size - 1;
    used_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty && faces[i] >= 0) set(keys[i], faces[i]);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> faces_;
  std::size_t mask_ = 0, used_ = 0;  // used_ counts erased slots too: they still end probes late
};

void checkFinite(const std::vector<Vec3>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
      throw InvalidInput("hull point " + std::to_string(i) + " has a NaN or infinite coordinate");
}

// Beneath-beyond incremental hull. A starting tetrahedron comes from extreme points; then each
// point strictly beyond some face replaces the faces it sees (found by flooding from one, since
// they are connected) with a fan from their horizon. With exact orientations, faces the point is
// coplanar with are kept, which is what makes coplanar and duplicate input safe: every new
// triangle is then non-degenerate and the surface stays convex. The tolerance only decides which
// points are close enough to the hull to skip, which always leaves the exact hull of a subset.
class HullBuilder {
 public:
  HullBuilder() = default;
  explicit HullBuilder(const std::vector<Vec3>& input) : HullBuilder(input, boundsOf(input)) {}
  // Snapped to a grid over `domain`, which must hold every point hulled (see GrowingHull).
  HullBuilder(const std::vector<Vec3>& input, const Bounds& domain) {
    const Vec3 e = domain.max - domain.min;
    const double widest = std::fmax(e.x, std::fmax(e.y, e.z));
    if (!(widest > 0)) return;
    origin_ = domain.min;
    scale_ = kGridSteps / widest;
    grid_.reserve(input.size());
    for (const Vec3& p : input) grid_.push_back(snap(p));
    eps_ = kRelativeEpsilon * domain.diagonal() * scale_;
    // Farthest from the centre first: an endpoint of a segment is never nearer than the points
    // along it, so points that end up inside a hull edge or face mostly arrive once it is there
    // and are skipped, rather than becoming vertices that later lie flat.
    const Vec3 c = boundsOf(input).centre();
    order_.resize(input.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    std::stable_sort(order_.begin(), order_.end(), [&](int i, int j) {
      return dot(at(input, i) - c, at(input, i) - c) > dot(at(input, j) - c, at(input, j) - c);
    });
  }

  // False when the points span no volume.
  bool build() {
    if (grid_.size() < 4 || !(eps_ > 0)) return false;
    if (!startTetrahedron()) return false;
    for (int i : order_) addPoint(i);
    return true;
  }

  // Adds `more` to a built hull as the input's next points: volume() then wants them appended.
  void addMore(const std::vector<Vec3>& more) {
    for (const Vec3& p : more) {
      grid_.push_back(snap(p));
      addPoint(static_cast<int>(grid_.size() - 1));
    }
  }

  // Drops the dead faces, so that a copy to grow from copies only the live ones.
  void compact() {
    std::vector<Face> live;
    for (const Face& f : faces_)
      if (f.alive) live.push_back(f);
    faces_.clear();
    aliveIds_.clear();
    visibleMark_.clear();
    edges_ = EdgeTable();
    for (const Face& f : live) addFace(f.v[0], f.v[1], f.v[2]);
  }

  // How far p lies outside the hull (negative inside), in the input's units.
  double distanceOutside(const Vec3& p) const {
    const Vec3 q = (p - origin_) * scale_;
    double best = -INFINITY;
    for (const Face& f : faces_)
      if (f.alive) best = std::fmax(best, dot(f.unit, q) - f.offset);
    return best / scale_;
  }

  // From the original coordinates, centred for precision.
  double volume(const std::vector<Vec3>& input) const {
    Bounds b;
    for (const Vec3& p : input) b.extend(p);
    const Vec3 c = b.centre();
    double sixfold = 0;
    for (const Face& f : faces_)
      if (f.alive) sixfold += dot(at(input, f.v[0]) - c, cross(at(input, f.v[1]) - c, at(input, f.v[2]) - c));
    return std::max(0.0, sixfold / 6.0);
  }

  ConvexHull result(const std::vector<Vec3>& input) const {
    ConvexHull hull;
    std::vector<int> remap(grid_.size(), -1);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        int& r = remap[static_cast<std::size_t>(f.v[k])];
        if (r < 0) {
          r = static_cast<int>(hull.vertices.size());
          hull.vertices.push_back(at(input, f.v[k]));
        }
        t[static_cast<std::size_t>(k)] = r;
      }
      hull.triangles.push_back(t);
    }
    return hull;
  }

 private:
  static Bounds boundsOf(const std::vector<Vec3>& input) {
    Bounds b;
    for (const Vec3& p : input) b.extend(p);
    return b;
  }
  IPoint snap(const Vec3& p) const {
    return {std::llround((p.x - origin_.x) * scale_), std::llround((p.y - origin_.y) * scale_),
            std::llround((p.z - origin_.z) * scale_)};
  }
  static const Vec3& at(const std::vector<Vec3>& v, int i) { return v[static_cast<std::size_t>(i)]; }
  const IPoint& g(int i) const { return grid_[static_cast<std::size_t>(i)]; }
  Vec3 asVec(int i) const {
    return {static_cast<double>(g(i).x), static_cast<double>(g(i).y), static_cast<double>(g(i).z)};
  }

  // Exact cross((b - a), (c - a)).
  void normalOf(int a, int b, int c, Int128 n[3]) const {
    const Int128 ux = g(b).x - g(a).x, uy = g(b).y - g(a).y, uz = g(b).z - g(a).z;
    const Int128 vx = g(c).x - g(a).x, vy = g(c).y - g(a).y, vz = g(c).z - g(a).z;
    n[0] = uy * vz - uz * vy;
    n[1] = uz * vx - ux * vz;
    n[2] = ux * vy - uy * vx;
  }
  // Sign of the exact orientation of point i against a plane through corner a with normal n.
  int side(const Int128 n[3], int a, int i) const {
    const Int128 o = n[0] * (g(i).x - g(a).x) + n[1] * (g(i).y - g(a).y) + n[2] * (g(i).z - g(a).z);
    return (o > 0) - (o < 0);
  }
  int side(const Face& f, int i) const { return side(f.n, f.v[0], i); }

  bool startTetrahedron() {
    // The two extremes along the widest axis, then the point farthest from their line, then the
    // point farthest from that plane; each must clear the tolerance, or the set is flat.
    const int n = static_cast<int>(grid_.size());
    std::int64_t lo[3] = {g(0).x, g(0).y, g(0).z}, hi[3] = {g(0).x, g(0).y, g(0).z};
    for (int i = 1; i < n; ++i) {
      const std::int64_t c[3] = {g(i).x, g(i).y, g(i).z};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const auto coord = [&](int i) { return axis == 0 ? g(i).x : (axis == 1 ? g(i).y : g(i).z); };
    int i0 = 0, i1 = 0;
    for (int i = 1; i < n; ++i) {
      if (coord(i) < coord(i0)) i0 = i;
      if (coord(i) > coord(i1)) i1 = i;
    }
    const Vec3 dir = normalized(asVec(i1) - asVec(i0));
    int i2 = -1;
    double best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = length(cross(asVec(i) - asVec(i0), dir));
      if (d > best) best = d, i2 = i;
    }
    if (i2 < 0) return false;
    Int128 normal[3];
    normalOf(i0, i1, i2, normal);
    const Vec3 unit = normalized(
        Vec3{static_cast<double>(normal[0]), static_cast<double>(normal[1]), static_cast<double>(normal[2])});
    int i3 = -1;
    best = eps_;
    for (int i = 0; i < n; ++i) {
      const double d = std::fabs(dot(asVec(i) - asVec(i0), unit));
      if (d > best && side(normal, i0, i) != 0) best = d, i3 = i;
    }
    if (i3 < 0) return false;
    if (side(normal, i0, i3) > 0) std::swap(i1, i2);  // keep (i0, i1, i2) facing away from i3
    addFace(i0, i1, i2);
    addFace(i0, i3, i1);
    addFace(i1, i3, i2);
    addFace(i2, i3, i0);
    return true;
  }

  void addFace(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    normalOf(a, b, c, f.n);
    f.unit = normalized(Vec3{static_cast<double>(f.n[0]), static_cast<double>(f.n[1]), static_cast<double>(f.n[2])});
    f.offset = dot(f.unit, asVec(a));
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(f);
    aliveIds_.push_back(id);
    for (int k = 0; k < 3; ++k) edges_.set(edgeKey(f.v[k], f.v[(k + 1) % 3]), id);
  }

  void addPoint(int i) {
    int start = -1;
    double farthest = eps_;
    const Vec3 p = asVec(i);
    std::size_t kept = 0;  // drops dead faces from the scan list as it goes
    for (std::size_t j = 0; j < aliveIds_.size(); ++j) {
      const int f = aliveIds_[j];
      const Face& face = faces_[static_cast<std::size_t>(f)];
      if (!face.alive) continue;
      aliveIds_[kept++] = f;
      const double d = dot(face.unit, p) - face.offset;
      if (d > farthest && side(face, i) > 0) farthest = d, start = f;
    }
    aliveIds_.resize(kept);
    if (start < 0) return;  // inside, or within the tolerance of the surface
    // Flood the faces strictly beyond which the point lies; `visibleMark_` holds the point that
    // marked each face.
    visibleMark_.resize(faces_.size(), -1);
    std::vector<int>& visible = visible_;
    std::vector<int>& stack = stack_;
    visible.assign(1, start);
    stack.assign(1, start);
    visibleMark_[static_cast<std::size_t>(start)] = i;
    while (!stack.empty()) {
      const Face& f = faces_[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int n = neighbour(f.v[k], f.v[(k + 1) % 3]);
        if (n < 0 || visibleMark_[static_cast<std::size_t>(n)] == i) continue;
        if (side(faces_[static_cast<std::size_t>(n)], i) > 0) {
          visibleMark_[static_cast<std::size_t>(n)] = i;
          visible.push_back(n);
          stack.push_back(n);
        }
      }
    }
    std::vector<std::array<int, 2>>& horizon = horizon_;
    horizon.clear();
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

  int neighbour(int a, int b) const { return edges_.find(edgeKey(b, a)); }

  std::vector<IPoint> grid_;
  std::vector<int> order_;  // the order points are added in
  Vec3 origin_;
  double scale_ = 0;  // grid steps per input unit
  double eps_ = 0;    // in grid steps
  std::vector<Face> faces_;
  std::vector<int> visibleMark_;
  std::vector<int> aliveIds_;         // a superset of the live faces, compacted by each scan
  EdgeTable edges_;                   // directed edge -> the face it bounds
  std::vector<int> visible_, stack_;  // scratch of addPoint, kept for its capacity
  std::vector<std::array<int, 2>> horizon_;
};

// The exact hull of rounded input can keep a vertex a hair outside a straight edge or a flat face
// (a rotated grid, say), which leaves needless vertices and sliver triangles with meaningless
// normals: a collision shape must not have those. Vertices where the surface is flat or a sliver
// within `tolerance` are dropped when they lie within it of the hull of their kept neighbours out
// to two rings (a subset of the rest, so this never drops a true corner), then the hull is rebuilt.
ConvexHull withoutFlatVertices(const ConvexHull& hull, double tolerance) {
  const std::size_t n = hull.vertices.size();
  const auto vertex = [&](int i) -> const Vec3& { return hull.vertices[static_cast<std::size_t>(i)]; };
  std::unordered_map<std::uint64_t, int> apexOf;  // directed edge -> the third corner of its triangle
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k)
      apexOf[edgeKey(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)])] =
          t[static_cast<std::size_t>((k + 2) % 3)];
  std::vector<char> suspect(n, 0);
  std::vector<std::vector<int>> ring(n);
  for (const auto& t : hull.triangles) {
    const Vec3 &p0 = vertex(t[0]), &p1 = vertex(t[1]), &p2 = vertex(t[2]);
    const Vec3 normal = cross(p1 - p0, p2 - p0);
    const double longest = std::fmax(length(p1 - p0), std::fmax(length(p2 - p1), length(p0 - p2)));
    bool flat = length(normal) < 10 * tolerance * longest;  // a sliver
    for (int k = 0; k < 3 && !flat; ++k) {
      const auto it = apexOf.find(edgeKey(t[static_cast<std::size_t>((k + 1) % 3)], t[static_cast<std::size_t>(k)]));
      flat = it != apexOf.end() && std::fabs(dot(normalized(normal), vertex(it->second) - p0)) <= tolerance;
    }
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = static_cast<std::size_t>(t[static_cast<std::size_t>(k)]);
      if (flat) suspect[v] = 1;
      ring[v].push_back(t[static_cast<std::size_t>((k + 1) % 3)]);
      ring[v].push_back(t[static_cast<std::size_t>((k + 2) % 3)]);
    }
  }
  std::vector<char> keep(n, 1);
  bool dropped = false;
  std::vector<int> mark(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!suspect[v]) continue;
    std::vector<Vec3> nearby;
    mark[v] = static_cast<int>(v);
    for (int u : ring[v])
      for (int w : ring[static_cast<std::size_t>(u)])
        for (int x : {u, w})
          if (keep[static_cast<std::size_t>(x)] && mark[static_cast<std::size_t>(x)] != static_cast<int>(v)) {
            mark[static_cast<std::size_t>(x)] = static_cast<int>(v);
            nearby.push_back(vertex(x));
          }
    HullBuilder local(nearby);
    if (local.build() && local.distanceOutside(hull.vertices[v]) <= tolerance) keep[v] = 0, dropped = true;
  }
  if (!dropped) return hull;
  std::vector<Vec3> vertices;
  for (std::size_t v = 0; v < n; ++v)
    if (keep[v]) vertices.push_back(hull.vertices[v]);
  HullBuilder clean(vertices);
  if (!clean.build()) return hull;  // cannot happen: each drop left a solid hull around it
  return clean.result(vertices);
}

double cross2(const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

}  // namespace

double convexHullVolume(const std::vector<Vec3>& points) {
  checkFinite(points);
  HullBuilder builder(points);
  return builder.build() ? builder.volume(points) : 0.0;
}

struct GrowingHull::Impl {
  std::vector<Vec3> points;
  Bounds domain;
  bool solid = false;
  HullBuilder built;  // of `points`, when solid
};

GrowingHull::GrowingHull(const std::vector<Vec3>& points, const Bounds& domain) {
  checkFinite(points);
  auto h = std::make_shared<Impl>();
  h->points = points;
  h->domain = domain;
  impl_ = h;
  for (const Vec3& p : points)
    if (!inside(p)) throw InvalidInput("a growing hull's point lies outside its domain");
  h->built = HullBuilder(points, domain);
  h->solid = h->built.build();
  if (h->solid) h->built.compact();
}

bool GrowingHull::inside(const Vec3& p) const {
  const Bounds& d = impl_->domain;
  return p.x >= d.min.x && p.x <= d.max.x && p.y >= d.min.y && p.y <= d.max.y && p.z >= d.min.z && p.z <= d.max.z;
}

double GrowingHull::volumeWith(const std::vector<Vec3>& more) const {
  std::vector<Vec3> all = impl_->points;
  all.insert(all.end(), more.begin(), more.end());
  if (!impl_->solid || !std::all_of(more.begin(), more.end(), [&](const Vec3& p) { return inside(p); }))
    return convexHullVolume(all);
  thread_local HullBuilder grown;  // assigned to, so that its vectors keep their capacity
  grown = impl_->built;
  grown.addMore(more);
  return grown.volume(all);
}

ConvexHull convexHull(const std::vector<Vec3>& points) {
  checkFinite(points);
  HullBuilder builder(points);
  if (!builder.build())
    throw InvalidInput("the " + std::to_string(points.size()) +
                       " hull points span no volume (fewer than 4, or all coplanar)");
  ConvexHull hull = builder.result(points);
  Bounds b;
  for (const Vec3& p : points) b.extend(p);
  return withoutFlatVertices(hull, kRelativeEpsilon * b.diagonal());
}

std::vector<std::array<double, 2>> convexHull2D(std::vector<std::array<double, 2>> pts) {
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!std::isfinite(pts[i][0]) || !std::isfinite(pts[i][1]))
      throw InvalidInput("2D hull point " + std::to_string(i) + " has a NaN or infinite coordinate");
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  // Andrew's monotone chain; collinear points are dropped, so callers need no tolerance.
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
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

bool convexHullContains2D(std::vector<std::array<double, 2>> points, const std::array<double, 2>& p) {
  const std::vector<std::array<double, 2>> hull = convexHull2D(std::move(points));  // counter-clockwise
  if (hull.size() >= 3) {
    for (std::size_t i = 0; i < hull.size(); ++i)
      if (cross2(hull[i], hull[(i + 1) % hull.size()], p) < 0) return false;
    return true;
  }
  if (hull.size() == 2) {  // collinear: p on the segment
    const auto& a = hull[0];
    const auto& b = hull[1];
    return cross2(a, b, p) == 0 && (p[0] - a[0]) * (p[0] - b[0]) + (p[1] - a[1]) * (p[1] - b[1]) <= 0;
  }
  return hull.size() == 1 && hull[0] == p;
}

double convexHullArea2D(const std::vector<std::array<double, 2>>& points) {
  const std::vector<std::array<double, 2>> hull = convexHull2D(points);
  if (hull.size() < 3) return 0.0;
  double twice = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    twice += a[0] * b[1] - b[0] * a[1];
  }
  return std::max(0.0, 0.5 * twice);
}

// Signed distance from p to the boundary of the convex hull of `points`, positive inside; 0 for
// a hull of no area.
double convexHullMargin2D(const std::vector<std::array<double, 2>>& points, const std::array<double, 2>& p) {
  const std::vector<std::array<double, 2>> hull = convexHull2D(points);
  if (hull.size() < 3) return 0;
  auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  double margin = INFINITY;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (len <= 0) continue;
    margin = std::min(margin, turn(a, b, p) / len);  // counter-clockwise hull: inside is left
  }
  return std::isfinite(margin) ? margin : 0;
}

double lineMargin2D(const std::vector<std::array<double, 2>>& points, const std::array<double, 2>& p,
                    const Vec3& axis) {
  const double h = std::hypot(axis.x, axis.y);
  if (points.size() < 2 || h < 0.98) return 0;  // tilted more than about 11 degrees
  const double ux = axis.x / h, uy = axis.y / h;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& q : points) {
    const double t = (q[0] - p[0]) * ux + (q[1] - p[1]) * uy;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return std::min(-lo, hi);
}

// Separating-axis test.
bool convexPolygonsOverlap2D(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b) {
  for (const auto* poly : {&a, &b}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const auto& p = (*poly)[i];
      const auto& q = (*poly)[(i + 1) % poly->size()];
      const double nx = q[1] - p[1], ny = p[0] - q[0];
      double minA = INFINITY, maxA = -INFINITY, minB = INFINITY, maxB = -INFINITY;
      for (const auto& v : a) {
        minA = std::min(minA, nx * v[0] + ny * v[1]);
        maxA = std::max(maxA, nx * v[0] + ny * v[1]);
      }
      for (const auto& v : b) {
        minB = std::min(minB, nx * v[0] + ny * v[1]);
        maxB = std::max(maxB, nx * v[0] + ny * v[1]);
      }
      if (maxA <= minB || maxB <= minA) return false;
    }
  }
  return true;
}

}  // namespace clutter
