#pragma once
// A region's outline on the XY plane, as the patterns and the placement test points against it.
#include <array>
#include <vector>

namespace clutter {

struct Region;

// The outer loop first, then holes.
struct RegionShape {
  std::vector<std::vector<std::array<double, 2>>> loops;
  double height = 0;                        // the region plane's height at its centroid
  bool contains(double x, double y) const;  // inside the outer loop and outside every hole
  // Distance to the nearest boundary edge, and that edge's unit direction.
  double nearestEdge(double x, double y, std::array<double, 2>* direction) const;
};

// The region's boundary loops projected on XY, at its centroid's height.
RegionShape regionShape(const Region& region);

}  // namespace clutter
