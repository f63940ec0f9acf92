#pragma once
// Regions (paper 3.2): connected sets of polygons whose normals lie within phi of world up, grown
// over gentler faces that curve on smoothly (a soft or curved seat).
#include <vector>

#include "clutter/context.h"
#include "clutter/mesh.h"
#include "clutter/random.h"

namespace clutter {

struct Region {
  Index objectIndex = 0;
  Index firstPolygon = 0;       // lowest polygon index: with objectIndex, the stable id
  std::vector<Index> polygons;  // ascending
  double area = 0;              // sum of Newell areas
  Vec3 normal;                  // area-weighted mean normal
  Vec3 centroid;                // area-weighted
  double planeOffset = 0;       // dot(normal, x) = planeOffset on the region's plane
  Bounds bounds;
  // Closed loops of boundary vertex positions, the outer (largest) loop first, then holes.
  std::vector<std::vector<Vec3>> boundaryLoops;
};

// Finds every region of one object. Faces within phi join across shared (welded) edges; a face
// tilted under the rest tilt joins a neighbour across a smooth bend (regions.cpp says how smooth);
// a set with no face within phi is none. The result is the set of connected components and does
// not depend on where a fill starts. phiRadians must lie in (0, pi/2). Lengths are in metres.
std::vector<Region> findRegions(const PolygonMesh& mesh, const EdgeMesh& edges, Index objectIndex, double phiRadians,
                                const Context* context = nullptr);

// Uniform random points on a region: a triangle picked in proportion to its area (by Walker's
// alias method, so a pick costs O(1)), then uniform barycentric weights (paper figure 5).
class RegionSampler {
 public:
  // Polls `context` as it goes: a region of a million polygons takes most of a second.
  RegionSampler(const PolygonMesh& mesh, const Region& region, const Context* context = nullptr);
  Vec3 sample(Random& random) const;
  double area() const { return area_; }

 private:
  // Corner and two edges, in floats relative to `origin_`: compact, and precise near the region.
  struct Piece {
    float corner[3], edge1[3], edge2[3];
  };
  struct Alias {
    float keep;   // probability of keeping this slot's own piece
    Index other;  // the piece taken otherwise
  };
  Vec3 origin_;
  double area_ = 0;
  std::vector<Piece> pieces_;
  std::vector<Alias> alias_;
};

}  // namespace clutter
