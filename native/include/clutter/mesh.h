#pragma once
// A furniture mesh made of indexed polygons (n-gons), and the welded edge structure over it.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "clutter/context.h"
#include "clutter/geometry.h"

namespace clutter {

using Index = std::uint32_t;
using Triangle = std::array<Index, 3>;
constexpr Index kNoIndex = 0xFFFFFFFFu;
// Ray tracing runs in single precision; coordinates past this lose all meaning there.
constexpr double kMaxCoordinate = 1e12;

// Polygons as Blender stores them: polygon p uses loops[loopStart[p] .. loopStart[p]+loopTotal[p]).
struct PolygonMesh {
  std::vector<Vec3> vertices;
  std::vector<Index> loopStart;
  std::vector<Index> loopTotal;
  std::vector<Index> loops;
  std::vector<Triangle> triangles;  // for ray tracing; empty means "triangulate the polygons"

  std::size_t polygonCount() const { return loopStart.size(); }
  Index corner(std::size_t polygon, Index i) const { return loops[loopStart[polygon] + i]; }
  // Throws InvalidInput naming `name` and the field at fault.
  void validate(const std::string& name) const;
  Bounds bounds() const;
};

// Newell's normal of a polygon: its direction is the normal, its length twice the area.
Vec3 newellVector(const PolygonMesh& mesh, std::size_t polygon);
// Area-weighted centroid of a (possibly non-planar) polygon, by a fan over its first corner.
Vec3 polygonCentroid(const PolygonMesh& mesh, std::size_t polygon);
// Triangulates one polygon by ear clipping in its own plane (fan for convex ones), in time close
// to linear in its corners on real outlines; polls `context` on large ones.
void triangulatePolygon(const PolygonMesh& mesh, std::size_t polygon, std::vector<Triangle>& out,
                        const Context* context = nullptr);
// Triangulates every polygon.
std::vector<Triangle> triangulate(const PolygonMesh& mesh, const Context* context = nullptr);

// Maps each vertex to the lowest-indexed vertex within `tolerance` of it (chains resolve to the
// first vertex met in index order), so seams split for UVs or hard edges join up again.
std::vector<Index> weldVertices(const std::vector<Vec3>& vertices, double tolerance, const Context* context = nullptr);

// Edge structure over welded vertices. Every polygon corner is a half-edge to the next corner;
// half-edges on the same undirected edge are grouped, so an edge may have one face (boundary or
// hole), two (manifold) or more (non-manifold). Collapsed edges (both ends welded) are skipped.
class EdgeMesh {
 public:
  EdgeMesh(const PolygonMesh& mesh, double relativeWeldTolerance, const Context* context = nullptr);

  const std::vector<Index>& welded() const { return welded_; }
  std::size_t halfEdgeCount() const { return halfEdgeFace_.size(); }
  std::size_t edgeCount() const { return edgeOffset_.empty() ? 0 : edgeOffset_.size() - 1; }
  Index firstHalfEdge(std::size_t polygon) const { return faceStart_[polygon]; }
  Index halfEdgeFace(Index h) const { return halfEdgeFace_[h]; }
  Index halfEdgeFrom(Index h) const { return halfEdgeFrom_[h]; }
  Index halfEdgeTo(Index h) const { return halfEdgeTo_[h]; }
  Index halfEdgeEdge(Index h) const { return halfEdgeEdge_[h]; }  // kNoIndex when collapsed
  std::size_t edgeFaceCount(std::size_t e) const { return edgeOffset_[e + 1] - edgeOffset_[e]; }
  const Index* edgeHalfEdgesBegin(std::size_t e) const { return &edgeHalfEdges_[edgeOffset_[e]]; }
  const Index* edgeHalfEdgesEnd(std::size_t e) const { return &edgeHalfEdges_[edgeOffset_[e + 1]]; }
  std::size_t faceCount() const { return faceStart_.size() - 1; }
  Index faceEnd(std::size_t polygon) const { return faceStart_[polygon + 1]; }

 private:
  std::vector<Index> welded_;
  std::vector<Index> faceStart_;  // polygon -> first half-edge; size polygons + 1
  std::vector<Index> halfEdgeFace_, halfEdgeFrom_, halfEdgeTo_, halfEdgeEdge_;
  std::vector<Index> edgeOffset_, edgeHalfEdges_;  // edge -> its half-edges (CSR)
};

}  // namespace clutter
