#include "clutter/mesh.h"

#include <algorithm>
#include <cmath>

#include "clutter/errors.h"
#include "detail/hash_table.h"

namespace clutter {

namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw InvalidInput("object '" + name + "': " + what);
}

}  // namespace

void PolygonMesh::validate(const std::string& name) const {
  if (vertices.empty()) fail(name, "mesh has no vertices");
  if (loopStart.empty()) fail(name, "mesh has no polygons");
  if (loopStart.size() != loopTotal.size())
    fail(name, "loop_start has " + std::to_string(loopStart.size()) + " entries but loop_total has " +
                   std::to_string(loopTotal.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& v = vertices[i];
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      fail(name, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
    if (std::fabs(v.x) > kMaxCoordinate || std::fabs(v.y) > kMaxCoordinate || std::fabs(v.z) > kMaxCoordinate)
      fail(name, "vertex " + std::to_string(i) + " has a coordinate beyond 1e12, too far for the ray tracer");
  }
  const std::size_t n = vertices.size();
  for (std::size_t p = 0; p < loopStart.size(); ++p) {
    if (loopTotal[p] < 3)
      fail(name,
           "polygon " + std::to_string(p) + " has " + std::to_string(loopTotal[p]) + " corners; at least 3 are needed");
    if (static_cast<std::uint64_t>(loopStart[p]) + loopTotal[p] > loops.size())
      fail(name,
           "polygon " + std::to_string(p) + " refers to loops beyond the " + std::to_string(loops.size()) + " given");
  }
  for (std::size_t i = 0; i < loops.size(); ++i)
    if (loops[i] >= n)
      fail(name, "loop " + std::to_string(i) + " refers to vertex " + std::to_string(loops[i]) + " but there are " +
                     std::to_string(n) + " vertices");
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (Index v : triangles[t])
      if (v >= n)
        fail(name, "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(v) + " but there are " +
                       std::to_string(n) + " vertices");
}

Bounds PolygonMesh::bounds() const {
  Bounds b;
  for (const Vec3& v : vertices) b.extend(v);
  return b;
}

Vec3 newellVector(const PolygonMesh& mesh, std::size_t polygon) {
  const Index count = mesh.loopTotal[polygon];
  Vec3 n;
  for (Index i = 0; i < count; ++i) {
    const Vec3& a = mesh.vertices[mesh.corner(polygon, i)];
    const Vec3& b = mesh.vertices[mesh.corner(polygon, (i + 1) % count)];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

Vec3 polygonCentroid(const PolygonMesh& mesh, std::size_t polygon) {
  const Index count = mesh.loopTotal[polygon];
  const Vec3& origin = mesh.vertices[mesh.corner(polygon, 0)];
  const Vec3 normal = normalized(newellVector(mesh, polygon));
  Vec3 sum;
  double total = 0;
  for (Index i = 1; i + 1 < count; ++i) {
    const Vec3& b = mesh.vertices[mesh.corner(polygon, i)];
    const Vec3& c = mesh.vertices[mesh.corner(polygon, i + 1)];
    const double w = dot(cross(b - origin, c - origin), normal);  // signed, so concave fans cancel
    sum += (origin + b + c) * (w / 3.0);
    total += w;
  }
  if (std::fabs(total) <= 0) {
    Vec3 mean;
    for (Index i = 0; i < count; ++i) mean += mesh.vertices[mesh.corner(polygon, i)];
    return mean / count;
  }
  return sum / total;
}

namespace {

// Triangulates a convex ring (indices in order) by halving it again and again rather than by a
// fan: a fan over thousands of corners is thousands of slivers through one corner, and a box
// lying anywhere on them meets hundreds at once, which ODE's trimesh collision pays per step.
template <class Ring, class Emit>
void splitConvex(const Ring& ring, Emit&& emit) {
  constexpr std::size_t kFanBelow = 32;  // small rings fan, as they always did
  if (ring.size() < 3) return;
  if (ring.size() < kFanBelow) {
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) emit(ring[0], ring[i], ring[i + 1]);
    return;
  }
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, ring.size() - 1}};  // closed by their chord
  while (!spans.empty()) {
    const auto [i, j] = spans.back();
    spans.pop_back();
    if (j - i < 2) continue;
    const std::size_t m = i + (j - i) / 2;
    emit(ring[i], ring[m], ring[j]);
    spans.push_back({i, m});
    spans.push_back({m, j});
  }
}

// Ear clipping of a simple polygon given in 2-D, counter-clockwise for `sign` > 0. Only reflex
// corners can lie inside an ear, so only they are tested, through a k-d tree over them that
// counts the ones still reflex under each node: a test skips every part of the polygon already
// clipped or convex, however large the ear's box. A 65,536-corner comb then takes milliseconds
// where testing every corner against every ear took seconds. Emits corner indices (into u, v);
// a self-intersecting remainder, where no ear is left, is fanned.
class EarClipper {
 public:
  EarClipper(const std::vector<double>& u, const std::vector<double>& v, double sign, const Context* context)
      : u_(u),
        v_(v),
        sign_(sign),
        context_(context),
        n_(u.size()),
        prev_(n_),
        next_(n_),
        reflex_(n_, 0),
        leaf_(n_, -1) {
    for (std::size_t i = 0; i < n_; ++i) {
      prev_[i] = (i + n_ - 1) % n_;
      next_[i] = (i + 1) % n_;
    }
    for (std::size_t i = 0; i < n_; ++i)
      if (area2(prev_[i], i, next_[i]) < 0) {
        reflex_[i] = 1;
        order_.push_back(i);
      }
    if (!order_.empty()) build(0, order_.size(), -1);
  }

  template <class Emit>
  void run(Emit&& emit) {
    std::size_t left = n_, ear = 0, stop = ear, polls = 0;
    bool relaxed = false;             // after a full turn finds no ear: flat (collinear) corners may go too
    while (left > 3 && live() > 0) {  // with no reflex corner left, the rest is convex
      if (++polls % 1024 == 0) checkCancelled(context_);
      const std::size_t a = prev_[ear], c = next_[ear];
      if (isEar(a, ear, c, relaxed)) {
        emit(a, ear, c);
        remove(ear);
        --left;
        refresh(a);
        refresh(c);
        ear = c;  // on along the ring: the next ears stay near
        stop = c;
        relaxed = false;
        continue;
      }
      ear = c;
      if (ear == stop) {
        if (relaxed) break;  // self-intersecting: fan what is left
        relaxed = true;
      }
    }
    std::vector<std::size_t> rest{ear};
    for (std::size_t b = next_[ear]; b != ear; b = next_[b]) rest.push_back(b);
    splitConvex(rest, emit);
  }

 private:
  struct Node {
    double lo[2], hi[2];     // box of its corners
    std::size_t begin, end;  // its corners in order_
    int parent, left = -1, right = -1;
    std::size_t live;  // of them still reflex
  };
  static constexpr std::size_t kLeafSize = 8;

  double area2(std::size_t a, std::size_t b, std::size_t c) const {
    return sign_ * ((u_[b] - u_[a]) * (v_[c] - v_[a]) - (u_[c] - u_[a]) * (v_[b] - v_[a]));
  }
  std::size_t live() const { return nodes_.empty() ? 0 : nodes_[0].live; }

  int build(std::size_t begin, std::size_t end, int parent) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}, begin, end, parent, -1, -1, end - begin});
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t p = order_[k];
      nodes_[id].lo[0] = std::fmin(nodes_[id].lo[0], u_[p]);
      nodes_[id].hi[0] = std::fmax(nodes_[id].hi[0], u_[p]);
      nodes_[id].lo[1] = std::fmin(nodes_[id].lo[1], v_[p]);
      nodes_[id].hi[1] = std::fmax(nodes_[id].hi[1], v_[p]);
    }
    if (end - begin <= kLeafSize) {
      for (std::size_t k = begin; k < end; ++k) leaf_[order_[k]] = id;
      return id;
    }
    const bool alongU = nodes_[id].hi[0] - nodes_[id].lo[0] >= nodes_[id].hi[1] - nodes_[id].lo[1];
    const std::vector<double>& key = alongU ? u_ : v_;
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(begin),
                     order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    const int l = build(begin, mid, id), r = build(mid, end, id);
    nodes_[static_cast<std::size_t>(id)].left = l;
    nodes_[static_cast<std::size_t>(id)].right = r;
    return id;
  }

  bool isEar(std::size_t a, std::size_t b, std::size_t c, bool relaxed) {
    const double turn = area2(a, b, c);
    if (relaxed ? turn < 0 : turn <= 0) return false;
    const double lo[2] = {std::fmin(u_[a], std::fmin(u_[b], u_[c])), std::fmin(v_[a], std::fmin(v_[b], v_[c]))};
    const double hi[2] = {std::fmax(u_[a], std::fmax(u_[b], u_[c])), std::fmax(v_[a], std::fmax(v_[b], v_[c]))};
    stack_.clear();
    if (!nodes_.empty()) stack_.push_back(0);
    while (!stack_.empty()) {
      const Node& node = nodes_[static_cast<std::size_t>(stack_.back())];
      stack_.pop_back();
      if (node.live == 0 || node.lo[0] > hi[0] || node.hi[0] < lo[0] || node.lo[1] > hi[1] || node.hi[1] < lo[1])
        continue;
      if (node.left >= 0) {
        stack_.push_back(node.left);
        stack_.push_back(node.right);
        continue;
      }
      for (std::size_t k = node.begin; k < node.end; ++k) {
        const std::size_t p = order_[k];
        if (!reflex_[p] || p == a || p == b || p == c) continue;
        if (u_[p] < lo[0] || u_[p] > hi[0] || v_[p] < lo[1] || v_[p] > hi[1]) continue;
        if (area2(a, b, p) >= 0 && area2(b, c, p) >= 0 && area2(c, a, p) >= 0) return false;
      }
    }
    return true;
  }

  void remove(std::size_t b) {
    next_[prev_[b]] = next_[b];
    prev_[next_[b]] = prev_[b];
    unmark(b);
  }

  void unmark(std::size_t i) {
    if (!reflex_[i]) return;
    reflex_[i] = 0;
    for (int n = leaf_[i]; n >= 0; n = nodes_[static_cast<std::size_t>(n)].parent)
      --nodes_[static_cast<std::size_t>(n)].live;
  }

  // A reflex corner only turns convex (or straight) as its neighbours are clipped; it then
  // blocks no ear, just as a straight corner never did.
  void refresh(std::size_t i) {
    if (reflex_[i] && area2(prev_[i], i, next_[i]) >= 0) unmark(i);
  }

  const std::vector<double>& u_;
  const std::vector<double>& v_;
  const double sign_;
  const Context* context_;
  const std::size_t n_;
  std::vector<std::size_t> prev_, next_;
  std::vector<char> reflex_;
  std::vector<int> leaf_;           // per corner: its k-d tree leaf, while reflex
  std::vector<std::size_t> order_;  // the reflex corners, as the tree splits them
  std::vector<Node> nodes_;         // 0 is the root
  std::vector<int> stack_;
};

}  // namespace

void triangulatePolygon(const PolygonMesh& mesh, std::size_t polygon, std::vector<Triangle>& out,
                        const Context* context) {
  const Index count = mesh.loopTotal[polygon];
  auto corner = [&](std::size_t i) { return mesh.corner(polygon, static_cast<Index>(i)); };
  if (count == 3) {
    out.push_back({corner(0), corner(1), corner(2)});
    return;
  }
  // Project onto the plane orthogonal to the dominant axis of the Newell normal.
  const Vec3 n = newellVector(mesh, polygon);
  const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  const double sign = n[drop] >= 0 ? 1.0 : -1.0;
  std::vector<double> u(count), v(count);
  for (Index i = 0; i < count; ++i) {
    const Vec3& p = mesh.vertices[corner(i)];
    u[i] = p[(drop + 1) % 3];
    v[i] = p[(drop + 2) % 3];
  }
  auto area2 = [&](std::size_t a, std::size_t b, std::size_t c) {
    return sign * ((u[b] - u[a]) * (v[c] - v[a]) - (u[c] - u[a]) * (v[b] - v[a]));
  };
  bool convex = true;
  for (std::size_t i = 0; i < count && convex; ++i) convex = area2(i, (i + 1) % count, (i + 2) % count) >= 0;
  if (convex || (n.x == 0 && n.y == 0 && n.z == 0)) {
    std::vector<std::size_t> ring(count);
    for (std::size_t i = 0; i < count; ++i) ring[i] = i;
    splitConvex(ring, [&](std::size_t a, std::size_t b, std::size_t c) {
      out.push_back({corner(a), corner(b), corner(c)});
    });
    return;
  }
  EarClipper(u, v, sign, context).run([&](std::size_t a, std::size_t b, std::size_t c) {
    out.push_back({corner(a), corner(b), corner(c)});
  });
}

std::vector<Triangle> triangulate(const PolygonMesh& mesh, const Context* context) {
  std::vector<Triangle> out;
  out.reserve(mesh.loops.size());
  for (std::size_t p = 0; p < mesh.polygonCount(); ++p) {
    if (p % kCancelPollInterval == 0) checkCancelled(context);
    triangulatePolygon(mesh, p, out, context);
  }
  return out;
}

std::vector<Index> weldVertices(const std::vector<Vec3>& vertices, double tolerance, const Context* context) {
  const std::size_t n = vertices.size();
  std::vector<Index> rep(n);
  if (!(tolerance > 0)) {  // exact matches only: sort, then join equal runs
    std::vector<Index> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(i);
    auto less = [&](Index a, Index c) {
      const Vec3 &p = vertices[a], &q = vertices[c];
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      if (p.z != q.z) return p.z < q.z;
      return a < c;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t i = 0; i < n; ++i) {
      const bool same = i > 0 && vertices[order[i - 1]].x == vertices[order[i]].x &&
                        vertices[order[i - 1]].y == vertices[order[i]].y &&
                        vertices[order[i - 1]].z == vertices[order[i]].z;
      rep[order[i]] = same ? rep[order[i - 1]] : order[i];
    }
    return rep;
  }
  // Cells twice the tolerance wide: every vertex within tolerance of p lies in one of the (at
  // most) 8 cells that the box p +- tolerance touches.
  const double cell = 2.0 * tolerance;
  Bounds b;
  for (const Vec3& v : vertices) b.extend(v);
  auto cellOf = [&](double x, double lo) { return static_cast<std::int64_t>(std::floor((x - lo) / cell)); };
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
           static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
           static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  };
  detail::KeyTable heads(n);                   // cell -> most recent representative in it
  std::vector<Index> nextInCell(n, kNoIndex);  // chain of representatives sharing a cell key
  const double tol2 = tolerance * tolerance;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % kCancelPollInterval == 0) checkCancelled(context);
    const Vec3& p = vertices[i];
    const std::int64_t x0 = cellOf(p.x - tolerance, b.min.x), x1 = cellOf(p.x + tolerance, b.min.x);
    const std::int64_t y0 = cellOf(p.y - tolerance, b.min.y), y1 = cellOf(p.y + tolerance, b.min.y);
    const std::int64_t z0 = cellOf(p.z - tolerance, b.min.z), z1 = cellOf(p.z + tolerance, b.min.z);
    Index best = kNoIndex;
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y)
        for (std::int64_t z = z0; z <= z1; ++z)
          for (Index r = heads.find(key(x, y, z)); r != kNoIndex; r = nextInCell[r]) {
            const Vec3 d = vertices[r] - p;
            if (dot(d, d) <= tol2 && r < best) best = r;
          }
    if (best != kNoIndex) {
      rep[i] = best;
      continue;
    }
    rep[i] = static_cast<Index>(i);
    const std::uint64_t k = key(cellOf(p.x, b.min.x), cellOf(p.y, b.min.y), cellOf(p.z, b.min.z));
    nextInCell[i] = heads.find(k);
    heads.set(k, static_cast<Index>(i));
  }
  return rep;
}

EdgeMesh::EdgeMesh(const PolygonMesh& mesh, double relativeWeldTolerance, const Context* context) {
  const Bounds b = mesh.bounds();
  welded_ = weldVertices(mesh.vertices, relativeWeldTolerance * b.diagonal(), context);
  const std::size_t faces = mesh.polygonCount();
  faceStart_.resize(faces + 1);
  std::size_t total = 0;
  for (std::size_t p = 0; p < faces; ++p) {
    faceStart_[p] = static_cast<Index>(total);
    total += mesh.loopTotal[p];
  }
  faceStart_[faces] = static_cast<Index>(total);
  halfEdgeFace_.resize(total);
  halfEdgeFrom_.resize(total);
  halfEdgeTo_.resize(total);
  halfEdgeEdge_.assign(total, kNoIndex);

  detail::KeyTable edgeOf(total / 2 + 1);
  std::vector<Index> counts;
  counts.reserve(total / 2 + 1);
  for (std::size_t p = 0; p < faces; ++p) {
    if (p % kCancelPollInterval == 0) checkCancelled(context);
    const Index count = mesh.loopTotal[p];
    for (Index i = 0; i < count; ++i) {
      const Index h = faceStart_[p] + i;
      const Index a = welded_[mesh.corner(p, i)], c = welded_[mesh.corner(p, (i + 1) % count)];
      halfEdgeFace_[h] = static_cast<Index>(p);
      halfEdgeFrom_[h] = a;
      halfEdgeTo_[h] = c;
      if (a == c) continue;
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, c)) << 32) | std::max(a, c);
      const Index e = edgeOf.findOrInsert(key, static_cast<Index>(counts.size()));
      if (e == counts.size()) counts.push_back(0);
      ++counts[e];
      halfEdgeEdge_[h] = e;
    }
  }
  edgeOffset_.resize(counts.size() + 1);
  edgeOffset_[0] = 0;
  for (std::size_t e = 0; e < counts.size(); ++e) edgeOffset_[e + 1] = edgeOffset_[e] + counts[e];
  edgeHalfEdges_.resize(edgeOffset_.back());
  std::vector<Index> fill(edgeOffset_.begin(), edgeOffset_.end() - 1);
  CancelPoll poll(context);
  for (Index h = 0; h < total; ++h) {
    poll();
    if (halfEdgeEdge_[h] != kNoIndex) edgeHalfEdges_[fill[halfEdgeEdge_[h]]++] = h;
  }
}

}  // namespace clutter
