#pragma once
// The pattern evaluation functions of paper 4.2.1, each returning a value in [0, 1], and the
// weighted mean that makes a candidate's fitness. All are pure functions of their arguments.
#include <array>
#include <complex>
#include <memory>
#include <optional>
#include <vector>

#include "clutter/pose.h"
#include "clutter/region_shape.h"

namespace clutter {

class GrowingHull;  // hull.h

struct PatternWeights {
  double containment = 1.0;
  double positional = 0.5;
  double defaultOrientation = 0.3;
  double orientationConformity = 0.3;
  double boundaryAlignment = 0.2;
  double disruption = 0.5;
  double attractor = 0.0;
  double facing = 0.0;
};

struct PatternScores {
  double containment = 1, positional = 1, defaultOrientation = 1, orientationConformity = 1, boundaryAlignment = 1,
         disruption = 1, attractor = 1, facing = 1;
};

// (A*P1 + B*P2 + ...) / (A + B + ...); 1 when every weight is 0.
double weightedFitness(const PatternScores& scores, const PatternWeights& weights);

struct Attractor {
  Vec3 centre;
  double radius = 0;     // 0 for a point; else a disc of this radius (full score inside)
  double falloff = 0.5;  // distance beyond the radius at which the score halves
};

// How far an earlier item moved during a candidate's settle.
struct Movement {
  double translation = 0;  // metres
  double rotation = 0;     // radians
};

namespace patterns {

// Fraction of the box's footprint (its XY projection) that lies inside the region.
double containment(const OrientedBox& box, const RegionShape& region);
// Sum of the volumes of the box and the batch's boxes over the volume of their joint convex hull
// (1 when the batch is empty): tight piles score high, scatter low.
double positionalConformity(const OrientedBox& box, const std::vector<OrientedBox>& batch);
// What positional conformity needs of a batch, computed once for the many candidates of an item:
// the summed volume, and the vertices of the boxes' joint hull (the hull of those and a box's
// corners is the hull of all the corners), and that hull, built once to add a box's corners to.
struct BatchHull {
  std::vector<Vec3> vertices;
  double volume = 0;
  std::size_t boxes = 0;
  std::shared_ptr<const GrowingHull> grown;  // none for an empty batch
};
BatchHull batchHull(const std::vector<OrientedBox>& batch);
double positionalConformity(const OrientedBox& box, const BatchHull& batch);
// 1 when the item stands as modelled (local +Z up), falling to 0 upside down.
double defaultOrientation(const Quat& rotation);
// 1 when the item's rotation matches the batch's mean orientation, modulo a box's symmetry (a
// half turn about its up axis: a book turned a quarter turn is not in line), 0 at a quarter turn.
double orientationConformity(const Quat& rotation, const std::vector<Quat>& batch);
// What orientation conformity needs of a batch, computed once for the many candidates of an item:
// the sum of world up seen in each item's frame, and of their unit half-turn headings.
struct BatchOrientation {
  Vec3 meanUp;
  std::complex<double> meanYaw = 0;
  std::size_t items = 0;
};
BatchOrientation batchOrientation(const std::vector<Quat>& batch);
double orientationConformity(const Quat& rotation, const BatchOrientation& batch);
// 1 when the side of the box nearest the region's edge is parallel to that edge, 0 at 45 degrees.
double boundaryAlignment(const OrientedBox& box, const RegionShape& region);
// How squared `box` lies to `under`, the item it rests on, as boundaryAlignment to an edge: 1 when
// their longer level sides run alike, 0 when crossed. By half turns where both are oblong (a book
// crossed on a book is not squared, and its overhang tips it), by quarter turns where either is
// square in plan.
double alignedWith(const OrientedBox& box, const OrientedBox& under);
// 1 when nothing moved, falling as earlier items are pushed (translation relative to the item's
// scale, rotation in radians).
double disruption(const std::vector<Movement>& moved, double itemScale);
// 1 at an attractor (or inside its radius), falling with distance; 1 when there is none.
double attraction(const Vec3& position, const std::vector<Attractor>& attractors);
// 1 when the item's local axis `localAxis` points straight to `openSide` (the side its region is
// seen from, horizontal), 0 when it points the other way; 1 when there is no such side.
double facing(const Quat& rotation, const Vec3& localAxis, const std::optional<Vec3>& openSide);

}  // namespace patterns
}  // namespace clutter
