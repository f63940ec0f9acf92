#pragma once
// What the physics world's pieces share (physics.cpp, physics_shapes.cpp, placed_items.cpp): a
// placed item, its collision shapes and contact manifold, and the store of placed items with its
// neighbourhood grid. The world's own; physics.h is what the rest of the core sees.
#include <ode/ode.h>

#include <array>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "physics.h"

namespace clutter::detail {

inline Bounds boxBounds(const OrientedBox& b) {
  Bounds out;
  for (const Vec3& c : b.corners()) out.extend(c);
  return out;
}

inline bool overlaps(const Bounds& a, const Bounds& b) {
  return a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y && a.min.z <= b.max.z &&
         b.min.z <= a.max.z;
}

inline Bounds expanded(const Bounds& b, double margin) {
  Bounds out = b;
  out.min = out.min - Vec3{margin, margin, margin};
  out.max = out.max + Vec3{margin, margin, margin};
  return out;
}

inline void setGeomPose(dGeomID g, const Pose& p) {
  dGeomSetPosition(g, p.position.x, p.position.y, p.position.z);
  dQuaternion q{p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z};
  dGeomSetQuaternion(g, q);
}

inline Pose poseOf(const OrientedBox& b) { return {b.centre, b.rotation}; }

inline Pose bodyPose(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  return {{p[0], p[1], p[2]}, normalizedQuat({q[0], q[1], q[2], q[3]})};
}

// A convex hull collider's data for ODE, about geomOrigin: the origin of the geom's frame in the
// box's (0 but for a hull that does not hold the box's centre).
struct HullCollider {
  std::vector<dReal> planes, points;
  std::vector<unsigned> polygons;
  Vec3 geomOrigin;
};

// A placed item. Its geom is made once, at commit (a hull's edges cost more to build than a
// settle's steps); out of a settle it is in no space, and a settle poses it, lends it to the
// dynamic or the context space, and takes it back. No collision state of ODE's survives that.
struct PlacedItem {
  OrientedBox box;  // its pose is the box's centre and rotation
  Bounds bounds;
  // Of its pose, kept for the many calls of surfacesBelow and highestUnder:
  std::array<Vec3, 3> axes;                      // box.axis(i)
  std::vector<std::array<double, 2>> footprint;  // footprintHull(box)
  ColliderKind kind = ColliderKind::Box;
  Collider collider;
  HullCollider hull;  // when the shape is a hull
  std::array<bool, 6> carriesByFace{true, true, true, true, true, true};
  bool carries = true;  // in its pose: whether its side up carries
  bool removed = false;
  dGeomID geom = nullptr;  // a placed item's own; copies and candidates have none
};

// --- The shapes and their contact manifold (physics_shapes.cpp) ---

// The XY convex hull of a box's corners, counter-clockwise.
std::vector<std::array<double, 2>> footprintHull(const OrientedBox& box);
// Which side is up decides whether an item carries.
void poseItem(PlacedItem& item, const Pose& pose);
// An item of `body` at `at`, its collider chosen by `shape` (and by how a round item lies).
PlacedItem makeItem(const Body& body, const Pose& at, CollisionShape shape);
// How many hull colliders makeItem has made on this thread: a hull among its latest few it reuses.
std::size_t hullCollidersMade();
// ODE's cylinder lies along its local Z: this turns Z onto the item's round axis.
Quat cylinderTurn(const PlacedItem& item);
// Where an item's geom lies when the item is at its box's pose.
Pose geomPose(const PlacedItem& item);
// A fresh geom for an item, posed, in `space` (or none). Its data points at the item, which
// outlives the geom, for hullManifold and for what supports a candidate.
dGeomID makeGeom(const PlacedItem& item, dSpaceID space);
// A body whose centre of mass is the item's volume centre; its geom is offset from it so that
// the geom's pose stays the box's (see boxPose).
dBodyID makeBody(dWorldID world, const PhysicsSettings& settings, dGeomID g, const PlacedItem& item);
// The item's box pose from its body's (see makeBody).
Pose boxPose(dBodyID b, const PlacedItem& item);
// Completes a hull's contacts `c` (n of them, room for `limit`) against the other geom.
int hullManifold(dGeomID a, dGeomID b, int n, int limit, std::vector<dContact>& c);

// A furniture object's trimesh, in `space`; its data is kept in the three lists, which outlive it.
struct FurnitureMeshes {
  std::vector<dTriMeshDataID> data;
  std::vector<std::vector<double>> vertices;
  std::vector<std::vector<dTriIndex>> indices;
};
void addFurnitureMesh(const SceneObject& o, FurnitureMeshes& meshes, dSpaceID space);

// --- The placed-item store and its neighbourhood grid (placed_items.cpp) ---

// Placed items by XY cell, for neighbourhood queries that do not scan every item. The cell
// follows the items' size (gridCell); an item or a query covering more than kMaxCells cells (a
// table-sized item among pens, a scene kilometres wide) is kept in, or answered from, a plain
// list instead, so no cost grows with the extent of anything.
struct PlacedItems {
  std::deque<PlacedItem> items;  // a deque: geoms point at their items, which must not move
  double gridCell = 0;

  static constexpr std::int64_t kMaxCells = 64;
  // An item's id and a copy of its bounds: a query rejects most of a cell's items, and reading
  // their bounds here spares it a cache miss on each item (land() asks 25 points a face pair).
  struct Entry {
    int id;
    Bounds bounds;
  };
  std::unordered_map<std::uint64_t, std::vector<Entry>> grid;
  std::vector<Entry> oversized;  // placed items in no cell

  static std::uint64_t cellKey(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y & 0xFFFFFFFF);
  }
  struct CellSpan {
    std::int64_t x0, x1, y0, y1;
    bool small;  // covers at most kMaxCells cells
  };
  CellSpan span(const Bounds& b) const;
  template <class F>
  static void forCells(const CellSpan& s, F&& f) {
    for (auto x = s.x0; x <= s.x1; ++x)
      for (auto y = s.y0; y <= s.y1; ++y) f(cellKey(x, y));
  }
  void index(int id);
  void unindex(int id);
  void move(int id, const Pose& to);
  // The items whose bounds overlap `query`, sorted.
  std::vector<int> near(const Bounds& query) const;
  // Calls f(id) for each of them, in no order and some more than once (an item in several cells).
  template <class F>
  void visitNear(const Bounds& query, F&& f) const;

  // The queries of PhysicsWorld's that read placed items only (physics.h says what they answer).
  // Each point (x, y) from one top down to one bottom: the items near them all are found once,
  // not per point (a footprint's samples lie in the same few cells).
  void surfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                     std::vector<double>& heights, std::vector<char>& carries, std::vector<int>* found = nullptr) const;
  double highestUnder(const OrientedBox& box, double ceiling, bool* carries);
};

}  // namespace clutter::detail
