#pragma once
// The physical world (ODE, paper 4.1): furniture as static trimeshes, placed clutter frozen into
// static geometry, and candidates settled as dynamic bodies together with only the placed items
// near them (asleep until something moving touches them), so that the cost of a settle does not
// grow with the clutter already placed.
#include <functional>
#include <memory>
#include <vector>

#include "clutter/context.h"
#include "clutter/physics_types.h"
#include "clutter/pose.h"
#include "clutter/scene_object.h"

namespace clutter {

// Installs ODE's handlers once per process (its default handlers abort, which would kill the
// user's Blender) and readies the calling thread to step worlds.
void initPhysicsForThread();

class PhysicsWorld {
 public:
  PhysicsWorld(const std::vector<SceneObject>& furniture, const PhysicsSettings& settings);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Settles a candidate from `spawn` with the placed items near it; the world is left exactly as
  // it was, so every candidate starts from the same snapshot. A candidate whose centre falls
  // below `giveUpBelow`, or for which `lost` (asked every few steps of its centre) says it is
  // lost, is stopped there, not at rest. Past 60% of its step limit, a candidate not yet at rest
  // is also stopped when `refused` says, of the state it is in (its pose, support and penetration,
  // as a settle's result gives them), at two of its asks in a row, that it would be refused
  // there. Polls `context` and throws Cancelled.
  using LostTest = std::function<bool(const Vec3& centre)>;
  using RefusedTest = std::function<bool(const SettleResult& now)>;
  SettleResult settle(const Body& spawn, double giveUpBelow = -INFINITY, const Context* context = nullptr,
                      const LostTest& lost = {}, const RefusedTest& refused = {});
  // Commits a settled candidate: the item is frozen at its settled pose, and the items it woke
  // take their settled poses. Returns the new item's id.
  int commit(const Body& spawn, const SettleResult& settled);

  // Per point (x, y), the height of the first placed item's surface below it from `top` down to
  // `bottom`, or -infinity, and whether that item carries others (true where none is); `found`,
  // when given, that item's id (-1 for none). (Furniture is the ray tracer's to answer: it is much
  // faster at it.)
  void placedSurfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                           std::vector<double>& heights, std::vector<char>& carries,
                           std::vector<int>* found = nullptr) const;

  // The highest top, below `ceiling`, of the placed items whose XY footprint overlaps that of
  // `box`; -infinity when none does. Rays alone miss an item that only a footprint's corner covers.
  double highestItemUnder(const OrientedBox& box, double ceiling, bool* carries = nullptr);

  // Whether any of `points` lies within `within` (XY) of an edge of a level furniture triangle
  // within `band` of `height`: its boundary or a diagonal inside a top.
  bool nearLevelEdge(const std::vector<std::array<double, 2>>& points, double height, double band, double within) const;

  // Whether furniture comes within `gap` of the convex hull of `body` (its box without one) in
  // `pose` from above: raised by `gap`, the hull touches furniture that pushes it down (a contact
  // normal more than physics.cpp's kPressedSlope below level). Only furniture whose bounds meet the hull's is
  // collided, each through ODE's own tree of its triangles: nothing grows with the scene's extent.
  bool pressedFromAbove(const Body& body, const Pose& pose, double gap);

  // Deepest contact of placed item `id`, shifted by `offset`, with furniture or any other placed
  // item; negative when it touches nothing. For plausibility checks.
  double contactDepth(int id, const Vec3& offset);

  // Takes placed item `id` out of the world (one that would not rest); its id stays unused.
  void remove(int id);

  const PhysicsStats& stats() const;
  std::size_t itemCount() const;
  Pose itemPose(int id) const;
  const OrientedBox& itemBox(int id) const;
  bool itemCarries(int id) const;  // whether, lying as it lies, it carries others

  // Steps every placed item as a dynamic body for `seconds`; returns the ids of those that moved
  // more than `tolerance` metres, and leaves all at their final poses. Polls `context` and throws
  // Cancelled, leaving the items where they were; reports its steps as its progress, 0 to 1.
  std::vector<int> finalSettle(double seconds, double tolerance, Context* context = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clutter
