#pragma once
// What the core computes on a mesh of indexed polygons (n-gons, scene_object.h's PolygonMesh):
// polygon normals, centroids and triangles, welding, and the welded edge structure over it.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "clutter/context.h"
#include "clutter/geometry.h"
#include "clutter/scene_object.h"

namespace clutter {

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
