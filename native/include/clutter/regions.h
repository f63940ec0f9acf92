#pragma once
// Regions (paper 3.2): connected sets of polygons whose normals lie within phi of world up.
#include <vector>

#include "clutter/mesh.h"
#include "clutter/random.h"

namespace clutter {

struct Region {
  Index objectIndex = 0;
  Index firstPolygon = 0;        // lowest polygon index: with objectIndex, the stable id
  std::vector<Index> polygons;   // ascending
  double area = 0;               // sum of Newell areas
  Vec3 normal;                   // area-weighted mean normal
  Vec3 centroid;                 // area-weighted
  double planeOffset = 0;        // dot(normal, x) = planeOffset on the region's plane
  Bounds bounds;
  // Closed loops of boundary vertex positions, the outer (largest) loop first, then holes.
  std::vector<std::vector<Vec3>> boundaryLoops;
};

// Finds every region of one object. Faces are joined across shared (welded) edges only when both
// qualify, so the result is the set of connected components and does not depend on where a fill
// starts. phiRadians must lie in (0, pi/2).
std::vector<Region> findRegions(const PolygonMesh& mesh, const EdgeMesh& edges, Index objectIndex,
                                double phiRadians);

// Uniform random points on a region: a triangle picked by area, then barycentric weights
// (paper figure 5).
class RegionSampler {
 public:
  RegionSampler(const PolygonMesh& mesh, const Region& region);
  Vec3 sample(Random& random) const;
  double area() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

 private:
  std::vector<std::array<Vec3, 3>> triangles_;
  std::vector<double> cumulative_;
};

}  // namespace clutter
