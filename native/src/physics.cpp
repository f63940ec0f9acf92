#include "clutter/physics.h"

#include <ode/ode.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "clutter/errors.h"
#include "clutter/hull.h"

namespace clutter {

namespace {

// Set once ODE has reported an error: its spaces may be left locked, so worlds are then leaked
// rather than destroyed, which would raise again inside a destructor and end the process.
std::atomic<bool> odeBroken{false};

[[noreturn]] void odeFailure(int errnum, const char* msg, va_list ap) {
  odeBroken = true;
  char text[512];
  std::vsnprintf(text, sizeof text, msg ? msg : "", ap);
  throw Error("ODE error " + std::to_string(errnum) + ": " + text);
}
void odeMessage(int, const char*, va_list) {}  // LCP chatter from dWorldStep: not for stderr

}  // namespace

void initPhysicsForThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(odeFailure);
    dSetDebugHandler(odeFailure);
    dSetMessageHandler(odeMessage);
  });
  thread_local bool ready = false;
  if (!ready) {
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw Error("ODE could not allocate data for a thread");
    ready = true;
  }
}

namespace {

Bounds boxBounds(const OrientedBox& b) {
  Bounds out;
  for (const Vec3& c : b.corners()) out.extend(c);
  return out;
}

bool overlaps(const Bounds& a, const Bounds& b) {
  return a.min.x <= b.max.x && b.min.x <= a.max.x && a.min.y <= b.max.y && b.min.y <= a.max.y &&
         a.min.z <= b.max.z && b.min.z <= a.max.z;
}

Bounds expanded(const Bounds& b, double margin) {
  Bounds out = b;
  out.min = out.min - Vec3{margin, margin, margin};
  out.max = out.max + Vec3{margin, margin, margin};
  return out;
}

void setGeomPose(dGeomID g, const Pose& p) {
  dGeomSetPosition(g, p.position.x, p.position.y, p.position.z);
  dQuaternion q{p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z};
  dGeomSetQuaternion(g, q);
}

Pose bodyPose(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  return {{p[0], p[1], p[2]}, normalizedQuat({q[0], q[1], q[2], q[3]})};
}

}  // namespace

struct PhysicsWorld::Impl {
  PhysicsSettings settings;
  dWorldID world = nullptr;
  dSpaceID furnitureSpace = nullptr, dynamicSpace = nullptr, contextSpace = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID ray = nullptr;
  std::vector<dTriMeshDataID> meshData;
  std::vector<std::vector<double>> meshVertices;
  std::vector<std::vector<dTriIndex>> meshIndices;

  // A placed item: its geometry lives outside every space until a settle needs it.
  struct Item {
    dGeomID geom = nullptr;
    OrientedBox box;
    Pose pose;
    Bounds bounds;
    std::vector<dReal> planes, points;  // convex data must outlive its geom
    std::vector<unsigned> polygons;
  };
  std::vector<Item> items;
  // Placed items by XY cell, for neighbourhood queries that do not scan every item.
  static constexpr double kCell = 0.25;
  std::unordered_map<std::uint64_t, std::vector<int>> grid;

  // Per-step collision state.
  std::vector<dContact> scratch;
  double deepest = 0;
  bool hitFurniture = false;

  static std::uint64_t cellKey(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y & 0xFFFFFFFF);
  }
  template <class F>
  void forCells(const Bounds& b, F&& f) {
    const auto x0 = static_cast<std::int64_t>(std::floor(b.min.x / kCell)),
               x1 = static_cast<std::int64_t>(std::floor(b.max.x / kCell));
    const auto y0 = static_cast<std::int64_t>(std::floor(b.min.y / kCell)),
               y1 = static_cast<std::int64_t>(std::floor(b.max.y / kCell));
    for (auto x = x0; x <= x1; ++x)
      for (auto y = y0; y <= y1; ++y) f(cellKey(x, y));
  }
  void index(int id) {
    forCells(items[static_cast<std::size_t>(id)].bounds, [&](std::uint64_t k) { grid[k].push_back(id); });
  }
  void unindex(int id) {
    forCells(items[static_cast<std::size_t>(id)].bounds, [&](std::uint64_t k) {
      auto& v = grid[k];
      v.erase(std::remove(v.begin(), v.end(), id), v.end());
    });
  }
  std::vector<int> near(const Bounds& query) {
    std::vector<int> found;
    forCells(query, [&](std::uint64_t k) {
      auto it = grid.find(k);
      if (it == grid.end()) return;
      for (int id : it->second)
        if (overlaps(items[static_cast<std::size_t>(id)].bounds, query)) found.push_back(id);
    });
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
  }

  dGeomID makeGeom(const Body& body, Item& item) {
    const Vec3& h = body.box.halfExtents;
    if (settings.shape == CollisionShape::ConvexHull && body.hull.size() >= 4) {
      const ConvexHull hull = convexHull(body.hull);
      for (const Vec3& v : hull.vertices) item.points.insert(item.points.end(), {v.x, v.y, v.z});
      for (const auto& t : hull.triangles) {
        const Vec3 &a = hull.vertices[static_cast<std::size_t>(t[0])], &b = hull.vertices[static_cast<std::size_t>(t[1])],
                   &c = hull.vertices[static_cast<std::size_t>(t[2])];
        const Vec3 n = normalized(cross(b - a, c - a));
        item.planes.insert(item.planes.end(), {n.x, n.y, n.z, dot(n, a)});
        item.polygons.insert(item.polygons.end(),
                             {3u, static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]), static_cast<unsigned>(t[2])});
      }
      return dCreateConvex(nullptr, item.planes.data(), static_cast<unsigned>(item.planes.size() / 4), item.points.data(),
                           static_cast<unsigned>(item.points.size() / 3), item.polygons.data());
    }
    return dCreateBox(nullptr, 2 * h.x, 2 * h.y, 2 * h.z);
  }

  dBodyID makeBody(dGeomID g, const OrientedBox& box, const Pose& pose) {
    dBodyID b = dBodyCreate(world);
    dMass m;
    const Vec3& h = box.halfExtents;
    dMassSetBox(&m, settings.density, 2 * h.x, 2 * h.y, 2 * h.z);
    dBodySetMass(b, &m);
    dGeomSetBody(g, b);
    setGeomPose(g, pose);
    return b;
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
      dSpaceCollide2(a, b, data, nearCallback);
      return;
    }
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb) return;
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    auto& c = self->scratch;
    const int n = dCollide(a, b, static_cast<int>(c.size()), &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      dContact& k = c[static_cast<std::size_t>(i)];
      k.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactRolling;
      k.surface.mu = self->settings.friction;
      k.surface.rho = self->settings.rollingFriction;
      k.surface.soft_erp = 0.4;
      k.surface.soft_cfm = 1e-6;
      self->deepest = std::max(self->deepest, static_cast<double>(k.geom.depth));
      if (dGeomGetSpace(a) == self->furnitureSpace || dGeomGetSpace(b) == self->furnitureSpace) self->hitFurniture = true;
      dJointAttach(dJointCreateContact(self->world, self->contacts, &k), ba, bb);
    }
  }

  void collide() {
    deepest = 0;
    hitFurniture = false;
    dSpaceCollide(dynamicSpace, this, nearCallback);
    // Each dynamic geom against the static spaces, which clean their own stale bounds first.
    const int n = dSpaceGetNumGeoms(dynamicSpace);
    for (int i = 0; i < n; ++i) {
      dGeomID g = dSpaceGetGeom(dynamicSpace, i);
      dSpaceCollide2(g, reinterpret_cast<dGeomID>(furnitureSpace), this, nearCallback);
      if (dSpaceGetNumGeoms(contextSpace) > 0) dSpaceCollide2(g, reinterpret_cast<dGeomID>(contextSpace), this, nearCallback);
    }
  }

  // Steps until every body rests or the step limit; returns the steps taken and whether it rested.
  std::pair<int, bool> run(const std::vector<dBodyID>& bodies, int maxSteps, bool quick) {
    int calm = 0, step = 0;
    for (; step < maxSteps; ++step) {
      collide();
      if (quick)
        dWorldQuickStep(world, settings.timeStep);
      else
        dWorldStep(world, settings.timeStep);
      dJointGroupEmpty(contacts);
      bool still = true;
      for (dBodyID b : bodies) {
        const dReal* v = dBodyGetLinearVel(b);
        const dReal* w = dBodyGetAngularVel(b);
        if (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > settings.restLinear ||
            std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) > settings.restAngular) {
          still = false;
          break;
        }
      }
      calm = still ? calm + 1 : 0;
      if (calm >= settings.restSteps) return {step + 1, true};
    }
    return {step, false};
  }
};

PhysicsWorld::PhysicsWorld(const std::vector<SceneObject>& furniture, const PhysicsSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  initPhysicsForThread();
  Impl& w = *impl_;
  w.settings = settings;
  if (!(settings.timeStep > 0) || settings.maxSteps < 1 || settings.contactsPerPair < 1)
    throw InvalidInput("physics settings: time step, step limit and contacts per pair must be positive");
  w.world = dWorldCreate();
  dWorldSetGravity(w.world, 0, 0, -9.81);
  dWorldSetERP(w.world, 0.4);
  dWorldSetCFM(w.world, 1e-6);
  dWorldSetContactSurfaceLayer(w.world, 0.0002);
  dWorldSetContactMaxCorrectingVel(w.world, 0.2);
  dWorldSetQuickStepNumIterations(w.world, 40);
  w.furnitureSpace = dSimpleSpaceCreate(nullptr);
  w.dynamicSpace = dHashSpaceCreate(nullptr);
  w.contextSpace = dHashSpaceCreate(nullptr);
  w.contacts = dJointGroupCreate(0);
  w.scratch.resize(static_cast<std::size_t>(settings.contactsPerPair));
  w.ray = dCreateRay(nullptr, 1.0);
  dGeomRaySetClosestHit(w.ray, 1);
  for (const SceneObject& o : furniture) {
    const std::vector<Triangle> tris = o.mesh.triangles.empty() ? triangulate(o.mesh) : o.mesh.triangles;
    if (tris.empty()) continue;
    std::vector<double> v;
    v.reserve(o.mesh.vertices.size() * 3);
    for (const Vec3& p : o.mesh.vertices) v.insert(v.end(), {p.x, p.y, p.z});
    std::vector<dTriIndex> idx;
    idx.reserve(tris.size() * 3);
    for (const Triangle& t : tris) idx.insert(idx.end(), {t[0], t[1], t[2]});
    w.meshVertices.push_back(std::move(v));
    w.meshIndices.push_back(std::move(idx));
    dTriMeshDataID data = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(data, w.meshVertices.back().data(), 3 * sizeof(double),
                                static_cast<int>(o.mesh.vertices.size()), w.meshIndices.back().data(),
                                static_cast<int>(w.meshIndices.back().size()), 3 * sizeof(dTriIndex));
    w.meshData.push_back(data);
    dCreateTriMesh(w.furnitureSpace, data, nullptr, nullptr, nullptr);
  }
}

PhysicsWorld::~PhysicsWorld() {
  if (odeBroken) {
    (void)impl_.release();
    return;
  }
  Impl& w = *impl_;
  for (auto& item : w.items)
    if (item.geom) dGeomDestroy(item.geom);
  if (w.ray) dGeomDestroy(w.ray);
  if (w.contextSpace) dSpaceDestroy(w.contextSpace);
  if (w.dynamicSpace) dSpaceDestroy(w.dynamicSpace);
  if (w.furnitureSpace) dSpaceDestroy(w.furnitureSpace);  // destroys the trimesh geoms it holds
  for (dTriMeshDataID d : w.meshData) dGeomTriMeshDataDestroy(d);
  if (w.contacts) dJointGroupDestroy(w.contacts);
  if (w.world) dWorldDestroy(w.world);
}

SettleResult PhysicsWorld::settle(const Body& spawn) {
  Impl& w = *impl_;
  initPhysicsForThread();
  const Bounds spawnBounds = boxBounds(spawn.box);
  // Items the candidate may touch take part; those just beyond hold them up as static context.
  Bounds reach = expanded(spawnBounds, w.settings.wakeMargin);
  reach.min.z -= spawn.box.halfExtents.x + spawn.box.halfExtents.y + spawn.box.halfExtents.z;
  const std::vector<int> woken = w.near(reach);
  double largest = 0;
  for (int id : woken) largest = std::max(largest, w.items[static_cast<std::size_t>(id)].bounds.diagonal());
  std::vector<int> context = w.near(expanded(reach, largest + w.settings.wakeMargin));

  Impl::Item candidate;
  candidate.geom = w.makeGeom(spawn, candidate);
  dSpaceAdd(w.dynamicSpace, candidate.geom);
  const Pose start{spawn.box.centre, spawn.box.rotation};
  std::vector<dBodyID> bodies{w.makeBody(candidate.geom, spawn.box, start)};
  for (int id : woken) {
    auto& item = w.items[static_cast<std::size_t>(id)];
    dSpaceAdd(w.dynamicSpace, item.geom);
    bodies.push_back(w.makeBody(item.geom, item.box, item.pose));
  }
  for (int id : context)
    if (!std::binary_search(woken.begin(), woken.end(), id)) {
      auto& item = w.items[static_cast<std::size_t>(id)];
      dSpaceAdd(w.contextSpace, item.geom);
      // Re-posing marks the geom dirty at the head of the space's list; a space cleans only the
      // dirty geoms at its head, so a clean geom added in front would hide stale ones behind it.
      setGeomPose(item.geom, item.pose);
    }

  SettleResult result;
  const auto [steps, rested] = w.run(bodies, w.settings.maxSteps, false);
  result.steps = steps;
  result.rested = rested;
  w.collide();  // contacts of the final state, for penetration and support
  dJointGroupEmpty(w.contacts);
  result.penetration = w.deepest;
  result.touchedFurniture = w.hitFurniture;
  result.pose = bodyPose(bodies[0]);
  result.woken = woken;
  for (std::size_t k = 0; k < woken.size(); ++k) {
    auto& item = w.items[static_cast<std::size_t>(woken[k])];
    const Pose after = bodyPose(bodies[k + 1]);
    result.wokenPoses.push_back(after);
    result.moved.push_back({length(after.position - item.pose.position), after.rotation.angleTo(item.pose.rotation)});
  }

  // Restore the snapshot: bodies go, geoms return to their frozen poses and leave the spaces.
  for (std::size_t k = 0; k < woken.size(); ++k) {
    auto& item = w.items[static_cast<std::size_t>(woken[k])];
    dGeomSetBody(item.geom, nullptr);
    setGeomPose(item.geom, item.pose);
    dSpaceRemove(w.dynamicSpace, item.geom);
  }
  for (int id : context)
    if (!std::binary_search(woken.begin(), woken.end(), id))
      dSpaceRemove(w.contextSpace, w.items[static_cast<std::size_t>(id)].geom);
  for (dBodyID b : bodies) dBodyDestroy(b);
  dGeomDestroy(candidate.geom);
  return result;
}

int PhysicsWorld::commit(const Body& spawn, const SettleResult& settled) {
  Impl& w = *impl_;
  for (std::size_t k = 0; k < settled.woken.size(); ++k) {
    const int id = settled.woken[k];
    auto& item = w.items[static_cast<std::size_t>(id)];
    w.unindex(id);
    item.pose = settled.wokenPoses[k];
    item.box.centre = item.pose.position;
    item.box.rotation = item.pose.rotation;
    item.bounds = boxBounds(item.box);
    setGeomPose(item.geom, item.pose);
    w.index(id);
  }
  Impl::Item item;
  item.geom = w.makeGeom(spawn, item);
  item.pose = settled.pose;
  item.box = {settled.pose.position, settled.pose.rotation, spawn.box.halfExtents};
  item.bounds = boxBounds(item.box);
  setGeomPose(item.geom, item.pose);
  w.items.push_back(std::move(item));
  const int id = static_cast<int>(w.items.size() - 1);
  w.index(id);
  return id;
}

double PhysicsWorld::surfaceBelow(double x, double y, double top, double bottom) {
  Impl& w = *impl_;
  const double reach = top - bottom;
  if (!(reach > 0)) return -std::numeric_limits<double>::infinity();
  dGeomRaySetLength(w.ray, reach);
  dGeomRaySet(w.ray, x, y, top, 0, 0, -1);
  double nearest = std::numeric_limits<double>::infinity();
  dContactGeom hit;
  const int count = dSpaceGetNumGeoms(w.furnitureSpace);
  for (int i = 0; i < count; ++i)
    if (dCollide(w.ray, dSpaceGetGeom(w.furnitureSpace, i), 1, &hit, sizeof(dContactGeom)) > 0)
      nearest = std::min(nearest, static_cast<double>(hit.depth));
  Bounds column;
  column.extend({x, y, bottom});
  column.extend({x, y, top});
  for (int id : w.near(column))
    if (dCollide(w.ray, w.items[static_cast<std::size_t>(id)].geom, 1, &hit, sizeof(dContactGeom)) > 0)
      nearest = std::min(nearest, static_cast<double>(hit.depth));
  return std::isinf(nearest) ? -std::numeric_limits<double>::infinity() : top - nearest;
}

std::size_t PhysicsWorld::itemCount() const { return impl_->items.size(); }
const Pose& PhysicsWorld::itemPose(int id) const { return impl_->items.at(static_cast<std::size_t>(id)).pose; }
const OrientedBox& PhysicsWorld::itemBox(int id) const { return impl_->items.at(static_cast<std::size_t>(id)).box; }

std::vector<int> PhysicsWorld::finalSettle(double seconds, double tolerance) {
  Impl& w = *impl_;
  initPhysicsForThread();
  std::vector<dBodyID> bodies;
  for (auto& item : w.items) {
    dSpaceAdd(w.dynamicSpace, item.geom);
    bodies.push_back(w.makeBody(item.geom, item.box, item.pose));
  }
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / w.settings.timeStep)));
  w.run(bodies, steps, false);
  std::vector<int> moved;
  for (std::size_t i = 0; i < w.items.size(); ++i) {
    auto& item = w.items[i];
    const Pose after = bodyPose(bodies[i]);
    if (length(after.position - item.pose.position) > tolerance) moved.push_back(static_cast<int>(i));
    dGeomSetBody(item.geom, nullptr);
    dSpaceRemove(w.dynamicSpace, item.geom);
    w.unindex(static_cast<int>(i));
    item.pose = after;
    item.box.centre = after.position;
    item.box.rotation = after.rotation;
    item.bounds = boxBounds(item.box);
    setGeomPose(item.geom, after);
    w.index(static_cast<int>(i));
  }
  for (dBodyID b : bodies) dBodyDestroy(b);
  return moved;
}

}  // namespace clutter
