#include "clutter/regions.h"

#include <algorithm>
#include <cmath>

#include "clutter/errors.h"

namespace clutter {

namespace {

// A face steeper than phi still joins a region (a soft or curved seat) when it tilts less than
// what friction holds an item on (0.5 in the physics: 26 degrees, with margin) and bends from its
// neighbour smoothly: by less than a crease, and no tighter than a cushion's radius of curvature
// (an office chair's dished seat; not a chair base's rounded legs, nor a table's rounded edge).
constexpr double kRestTilt = 20.0 * M_PI / 180.0;
constexpr double kCrease = 10.0 * M_PI / 180.0;
constexpr double kMinRadius = 0.3;  // metres, as regions are found in notional units

// Chains a region's boundary half-edges into closed loops of vertex positions, the largest
// (by area projected on XY) first.
std::vector<std::vector<Vec3>> boundaryLoops(const PolygonMesh& mesh, const EdgeMesh& edges,
                                             const std::vector<Index>& polygons, const std::vector<int>& regionOfFace,
                                             int region, const Context* context) {
  std::vector<Index> boundary;
  CancelPoll poll(context);
  for (Index p : polygons)
    for (Index h = edges.firstHalfEdge(p); h < edges.faceEnd(p); ++h) {
      poll();
      const Index e = edges.halfEdgeEdge(h);
      if (e == kNoIndex) continue;
      int inRegion = 0;
      for (const Index* o = edges.edgeHalfEdgesBegin(e); o != edges.edgeHalfEdgesEnd(e); ++o)
        inRegion += regionOfFace[edges.halfEdgeFace(*o)] == region;
      if (inRegion == 1) boundary.push_back(h);
    }
  // Outgoing boundary half-edges by start vertex, sorted so that the walk is deterministic.
  std::sort(boundary.begin(), boundary.end(), [&](Index a, Index b) {
    return edges.halfEdgeFrom(a) != edges.halfEdgeFrom(b) ? edges.halfEdgeFrom(a) < edges.halfEdgeFrom(b) : a < b;
  });
  auto firstFrom = [&](Index v) {
    return std::lower_bound(boundary.begin(), boundary.end(), v,
                            [&](Index h, Index vertex) { return edges.halfEdgeFrom(h) < vertex; });
  };
  std::vector<char> used(boundary.size(), 0);
  std::vector<std::vector<Vec3>> loops;
  std::vector<double> loopArea;
  for (std::size_t start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    std::vector<Vec3> loop;
    std::size_t current = start;
    const Index origin = edges.halfEdgeFrom(boundary[start]);
    while (true) {
      used[current] = 1;
      loop.push_back(mesh.vertices[edges.halfEdgeFrom(boundary[current])]);
      const Index to = edges.halfEdgeTo(boundary[current]);
      if (to == origin) break;
      std::size_t next = boundary.size();
      for (auto it = firstFrom(to); it != boundary.end() && edges.halfEdgeFrom(*it) == to; ++it) {
        const std::size_t k = static_cast<std::size_t>(it - boundary.begin());
        if (!used[k]) {
          next = k;
          break;
        }
      }
      if (next == boundary.size()) break;  // open chain (non-manifold corner): keep what we have
      current = next;
    }
    double area = 0;  // projected onto the horizontal plane, for ordering only
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec3 &a = loop[i], &b = loop[(i + 1) % loop.size()];
      area += a.x * b.y - b.x * a.y;
    }
    loops.push_back(std::move(loop));
    loopArea.push_back(std::fabs(area));
  }
  std::vector<std::size_t> order(loops.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return loopArea[a] > loopArea[b]; });
  std::vector<std::vector<Vec3>> sorted;
  for (std::size_t i : order) sorted.push_back(std::move(loops[i]));
  return sorted;
}

}  // namespace

std::vector<Region> findRegions(const PolygonMesh& mesh, const EdgeMesh& edges, Index objectIndex, double phiRadians,
                                const Context* context) {
  if (!(phiRadians > 0 && phiRadians < M_PI / 2)) throw InvalidInput("phi must lie strictly between 0 and 90 degrees");
  const std::size_t faces = mesh.polygonCount();
  const double cosPhi = std::cos(phiRadians), cosRest = std::cos(std::max(phiRadians, kRestTilt)),
               cosCrease = std::cos(kCrease);
  // acos(n . up) < phi  <=>  n.z > cos(phi), for a unit normal n.
  std::vector<Vec3> newell(faces), unit(faces);
  std::vector<int> regionOfFace(faces, -1);
  std::vector<char> flat(faces, 0);            // within phi of up: a region's core
  constexpr int kCandidate = -2, kLoose = -3;  // kLoose: a gentle patch with no flat face
  for (std::size_t p = 0; p < faces; ++p) {
    if (p % kCancelPollInterval == 0) checkCancelled(context);
    newell[p] = newellVector(mesh, p);
    const double len = length(newell[p]);
    if (!(len > 0)) continue;
    unit[p] = newell[p] / len;
    if (unit[p].z > cosRest) regionOfFace[p] = kCandidate;
    flat[p] = unit[p].z > cosPhi;
  }
  // Flat faces join across any shared edge; a gentler face (under what friction holds) joins a
  // neighbour only across a smooth bend, so a cushion's crown is one region but a table's
  // chamfer or a sloping board beyond a crease is not.
  std::vector<Vec3> centre(faces);
  for (std::size_t p = 0; p < faces; ++p)
    if (regionOfFace[p] == kCandidate) centre[p] = polygonCentroid(mesh, p);
  auto joins = [&](Index p, Index q) {
    if (flat[p] && flat[q]) return true;
    const double c = dot(unit[p], unit[q]);
    return c > cosCrease && std::acos(std::min(1.0, c)) * kMinRadius <= length(centre[p] - centre[q]);
  };
  std::vector<Region> regions;
  std::vector<Index> stack;
  for (std::size_t seed = 0; seed < faces; ++seed) {
    if (seed % kCancelPollInterval == 0) checkCancelled(context);
    if (regionOfFace[seed] != kCandidate) continue;
    const int id = static_cast<int>(regions.size());
    Region region;
    region.objectIndex = objectIndex;
    regionOfFace[seed] = id;
    stack.assign(1, static_cast<Index>(seed));
    bool cored = false;
    for (std::size_t visited = 1; !stack.empty(); ++visited) {
      if (visited % kCancelPollInterval == 0) checkCancelled(context);
      const Index p = stack.back();
      stack.pop_back();
      region.polygons.push_back(p);
      cored = cored || flat[p];
      for (Index h = edges.firstHalfEdge(p); h < edges.faceEnd(p); ++h) {
        const Index e = edges.halfEdgeEdge(h);
        if (e == kNoIndex) continue;
        for (const Index* o = edges.edgeHalfEdgesBegin(e); o != edges.edgeHalfEdgesEnd(e); ++o) {
          const Index q = edges.halfEdgeFace(*o);
          if (regionOfFace[q] == kCandidate && joins(p, q)) {
            regionOfFace[q] = id;
            stack.push_back(q);
          }
        }
      }
    }
    if (!cored) {  // a slope alone is no surface to put things on
      for (Index p : region.polygons) regionOfFace[p] = kLoose;
      continue;
    }
    CancelPoll poll(context);  // a region may hold millions of polygons
    std::sort(region.polygons.begin(), region.polygons.end(), [&](Index a, Index b) {
      poll();
      return a < b;
    });
    region.firstPolygon = region.polygons.front();
    Vec3 normalSum, centroidSum;
    for (Index p : region.polygons) {
      poll();
      const double a = 0.5 * length(newell[p]);
      region.area += a;
      normalSum += newell[p];
      centroidSum += polygonCentroid(mesh, p) * a;
      for (Index i = 0; i < mesh.loopTotal[p]; ++i) region.bounds.extend(mesh.vertices[mesh.corner(p, i)]);
    }
    region.normal = normalized(normalSum);
    region.centroid = region.area > 0 ? centroidSum / region.area : region.bounds.centre();
    region.planeOffset = dot(region.normal, region.centroid);
    regions.push_back(std::move(region));
  }
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (r % 1024 == 0) checkCancelled(context);
    regions[r].boundaryLoops =
        boundaryLoops(mesh, edges, regions[r].polygons, regionOfFace, static_cast<int>(r), context);
  }
  return regions;
}

RegionSampler::RegionSampler(const PolygonMesh& mesh, const Region& region, const Context* context)
    : origin_(region.centroid) {
  std::vector<Triangle> tris;
  std::vector<double> areas;
  auto store = [](const Vec3& v, float* out) {
    out[0] = static_cast<float>(v.x);
    out[1] = static_cast<float>(v.y);
    out[2] = static_cast<float>(v.z);
  };
  std::size_t polled = 0;
  for (Index p : region.polygons) {
    if (++polled % 4096 == 0) checkCancelled(context);
    tris.clear();
    triangulatePolygon(mesh, p, tris, context);
    for (const Triangle& t : tris) {
      const Vec3 a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
      const double area = 0.5 * length(cross(e1, e2));
      if (!(area > 0)) continue;
      area_ += area;
      areas.push_back(area);
      Piece piece;
      store(a - origin_, piece.corner);
      store(e1, piece.edge1);
      store(e2, piece.edge2);
      pieces_.push_back(piece);
    }
  }
  // Vose's construction of the alias table.
  const std::size_t n = pieces_.size();
  alias_.resize(n);
  std::vector<double> scaled(n);
  std::vector<Index> small, large;
  CancelPoll poll(context);
  for (std::size_t i = 0; i < n; ++i) {
    poll();
    scaled[i] = areas[i] * static_cast<double>(n) / area_;
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<Index>(i));
  }
  while (!small.empty() && !large.empty()) {
    poll();
    const Index s = small.back(), l = large.back();
    small.pop_back();
    alias_[s] = {static_cast<float>(scaled[s]), l};
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  for (Index i : large) alias_[i] = {1.0f, i};
  for (Index i : small) alias_[i] = {1.0f, i};  // rounding leftovers
}

Vec3 RegionSampler::sample(Random& random) const {
  if (pieces_.empty()) throw Error("cannot sample a region of zero area");
  const double pick = random.uniform() * static_cast<double>(pieces_.size());
  const std::size_t slot = std::min(static_cast<std::size_t>(pick), pieces_.size() - 1);
  const Alias& a = alias_[slot];
  const Piece& p = pieces_[pick - static_cast<double>(slot) < a.keep ? slot : a.other];
  // Uniform barycentric weights: w1 = 1 - sqrt(r1), w2 = sqrt(r1) (1 - r2), w3 = sqrt(r1) r2.
  // One draw gives both: its high and low 32 bits.
  const std::uint64_t bits = random.next();
  const double s = std::sqrt(static_cast<double>(bits >> 32) * 0x1.0p-32),
               t = static_cast<double>(bits & 0xFFFFFFFFu) * 0x1.0p-32;
  const double u = s * (1 - t), v = s * t;
  return {origin_.x + p.corner[0] + u * p.edge1[0] + v * p.edge2[0],
          origin_.y + p.corner[1] + u * p.edge1[1] + v * p.edge2[1],
          origin_.z + p.corner[2] + u * p.edge1[2] + v * p.edge2[2]};
}

}  // namespace clutter
