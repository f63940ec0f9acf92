#pragma once
// Ray queries over ALL scene geometry (Embree 3): region visibility (paper 3.3) and clearance.
#include <cstdint>
#include <memory>
#include <vector>

#include "clutter/context.h"
#include "clutter/mesh.h"
#include "clutter/random.h"
#include "clutter/regions.h"

namespace clutter {

// `count` unit directions on the upper (+Z) hemisphere, evenly spaced along a generalised spiral
// (Saff and Kuijlaars): equal-area bands in z, with the azimuth stepped by 3.6 / sqrt(N) over
// the band's radius, N being the point count of the whole sphere.
std::vector<Vec3> hemisphereSpiral(int count);

struct VisibilityQuery;

// One Embree scene holding every object's triangles. Queries are thread-safe once committed.
class RayScene {
 public:
  RayScene();
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  void addMesh(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
               const Context* context = nullptr);
  // Builds the BVH; throws Error on an Embree failure, and Cancelled (polled during the build)
  // when the context is cancelled.
  void commit(const Context* context = nullptr);
  const Bounds& bounds() const;

  // Distance to the first hit, or +infinity. `leaving`, when given, says whether the ray hit the
  // back of an outward (counter-clockwise) face: it started inside a closed object. A hit beyond
  // `reach` may be missed (+infinity): Embree then skips what lies beyond it. `normal`, when
  // given, takes the hit face's unit normal.
  double firstHit(const Vec3& origin, const Vec3& direction, bool* leaving = nullptr,
                  double reach = std::numeric_limits<double>::infinity(), Vec3* normal = nullptr) const;
  // The Embree scene, for benchmarks that measure Embree alone on the same geometry.
  void* embreeScene() const;

 private:
  // Builds its ray stream straight into Embree's layout, with no intermediate copy.
  friend struct Sight regionSight(const RayScene&, const RegionSampler&, const Vec3&, const VisibilityQuery&,
                                  const std::vector<Vec3>&, Random&);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct VisibilityQuery {
  Vec3 centre;           // hemisphere centre
  double radius;         // hemisphere radius
  int rays;              // one ray per spiral point
  double surfaceOffset;  // targets are lifted this far along the normal to skip the region itself
};

// What rays from the hemisphere's spiral points to random points of the region see of it.
struct Sight {
  double visibility = 1;  // the fraction of rays that arrive unoccluded
  // The mean of the unit directions from the region back to where the arriving rays came from
  // (zero when none arrives): its horizontal part points to the side it is seen from, and is the
  // longer the more it is seen from that side alone.
  Vec3 seenFrom{0, 0, 0};
};
Sight regionSight(const RayScene& scene, const RegionSampler& sampler, const Vec3& normal, const VisibilityQuery& query,
                  const std::vector<Vec3>& spiral, Random& random);

// Free height above the region where it has the most: the farthest that `rays` upward rays from
// random region points travel before a hit (+infinity when one meets nothing). A lamp or a bin on
// a table, or a sofa's back leaning over its seat, covers only part of it: the job's region map
// (region_map.h) holds the free height per cell.
double regionClearance(const RayScene& scene, const RegionSampler& sampler, int rays, double surfaceOffset,
                       Random& random);

}  // namespace clutter
