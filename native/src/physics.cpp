#include "clutter/physics.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "clutter/errors.h"
#include "clutter/hull.h"

namespace clutter {

namespace {

// What an ODE error does to the world whose call is under way on this thread (see OdeCall). Raised
// while its spaces collide or its world steps, it may leave a space locked, and destroying that
// would raise again inside a destructor and end the process: that one world is then leaked.
// Every other world, before or after, is destroyed as usual.
struct OdeState {
  bool locked = false;  // inside a collide or a step
  bool broken = false;  // an error came while locked
};
thread_local OdeState* odeCaller = nullptr;

[[noreturn]] void odeFailure(int errnum, const char* msg, va_list ap) {
  if (odeCaller && odeCaller->locked) odeCaller->broken = true;
  char text[512];
  std::vsnprintf(text, sizeof text, msg ? msg : "", ap);
  throw Error("ODE error " + std::to_string(errnum) + ": " + text);
}
void odeMessage(int, const char*, va_list) {}  // solver chatter: not for the user's stderr

// Names the world making ODE calls on this thread for the length of one of its methods.
class OdeCall {
 public:
  explicit OdeCall(OdeState& state) : previous_(odeCaller) { odeCaller = &state; }
  ~OdeCall() { odeCaller = previous_; }
  OdeCall(const OdeCall&) = delete;
  OdeCall& operator=(const OdeCall&) = delete;

 private:
  OdeState* previous_;
};

// Marks a collide or a step; left by an exception, the mark stays, as the lock it stands for may.
struct OdeLocked {
  explicit OdeLocked(OdeState& state) : state_(state) { state_.locked = true; }
  ~OdeLocked() { if (!state_.broken) state_.locked = false; }
  OdeLocked(const OdeLocked&) = delete;
  OdeLocked& operator=(const OdeLocked&) = delete;

 private:
  OdeState& state_;
};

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

Pose poseOf(const OrientedBox& b) { return {b.centre, b.rotation}; }


Pose bodyPose(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  return {{p[0], p[1], p[2]}, normalizedQuat({q[0], q[1], q[2], q[3]})};
}

}  // namespace

constexpr int kItemContacts = 4;
// The hull manifold (hullManifold): how far the direction tilts to pick a side's corner, how near
// the contact plane a corner must come, how far apart contacts are, and the probing ray's lead-in.
constexpr double kManifoldTilt = 0.1;
constexpr double kManifoldSlack = 0.00005;  // m: 0.5 mm propped a pen 6 degrees off its rest on a phantom corner
constexpr double kManifoldSpacing = 0.005;  // m
constexpr double kManifoldProbe = 0.01;     // m
constexpr int kLostEvery = 8;  // steps between asking a settle's `lost` test: it may cost a polygon test

struct PhysicsWorld::Impl {
  ~Impl() {
    if (ode.broken) return;  // leaked: see OdeState
    for (Item& item : items)
      if (item.geom) dGeomDestroy(item.geom);
    if (contextSpace) dSpaceDestroy(contextSpace);
    if (dynamicSpace) dSpaceDestroy(dynamicSpace);
    if (furnitureSpace) dSpaceDestroy(furnitureSpace);  // destroys the trimesh geoms it holds
    for (dTriMeshDataID d : meshData) dGeomTriMeshDataDestroy(d);
    if (contacts) dJointGroupDestroy(contacts);
    if (world) dWorldDestroy(world);
  }
  OdeState ode;
  PhysicsSettings settings;
  dWorldID world = nullptr;
  dSpaceID furnitureSpace = nullptr, dynamicSpace = nullptr, contextSpace = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<dTriMeshDataID> meshData;
  std::vector<std::vector<double>> meshVertices;
  std::vector<std::vector<dTriIndex>> meshIndices;

  // A placed item. Its geom is made once, at commit (a hull's edges cost more to build than a
  // settle's steps); out of a settle it is in no space, and a settle poses it, lends it to the
  // dynamic or the context space, and takes it back. No collision state of ODE's survives that.
  struct Item {
    OrientedBox box;  // its pose is the box's centre and rotation
    Bounds bounds;
    ColliderKind kind = ColliderKind::Box;
    Collider collider;
    std::vector<dReal> planes, points;  // convex hull data, when the shape is a hull
    std::vector<unsigned> polygons;
    std::array<bool, 6> carriesByFace{true, true, true, true, true, true};
    bool carries = true;  // in its pose: whether its side up carries
    bool removed = false;
    dGeomID geom = nullptr;  // a placed item's own; copies and candidates have none
  };
  std::deque<Item> items;  // a deque: geoms point at their items, which must not move
  PhysicsStats stats;
  // Per-step collision state.
  std::vector<dContact> scratch;
  double deepest = 0;
  dBodyID watched = nullptr;  // the body whose supporting contacts are recorded
  std::vector<std::array<double, 2>> support;
  std::vector<double> supportHeights;
  bool supportOnClutter = false, supportOnNonCarrier = false;

  // Placed items by XY cell, for neighbourhood queries that do not scan every item. The cell
  // follows the items' size (settings.gridCell); an item or a query covering more than
  // kMaxCells cells (a table-sized item among pens, a scene kilometres wide) is kept in, or
  // answered from, a plain list instead, so no cost grows with the extent of anything.
  static constexpr std::int64_t kMaxCells = 64;
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  std::vector<int> oversized;  // placed items in no cell

  static std::uint64_t cellKey(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ static_cast<std::uint64_t>(y & 0xFFFFFFFF);
  }
  struct CellSpan {
    std::int64_t x0, x1, y0, y1;
    bool small;  // covers at most kMaxCells cells
  };
  CellSpan span(const Bounds& b) const {
    const double c = settings.gridCell;
    // Clamped first, so that no bound casts out of range (nor a NaN to anything).
    auto cell = [c](double v) {
      return static_cast<std::int64_t>(std::floor(std::clamp(v / c, -1e15, 1e15)));
    };
    CellSpan s{cell(b.min.x), cell(b.max.x), cell(b.min.y), cell(b.max.y), false};
    s.small = s.x1 - s.x0 < kMaxCells && s.y1 - s.y0 < kMaxCells && (s.x1 - s.x0 + 1) * (s.y1 - s.y0 + 1) <= kMaxCells;
    return s;
  }
  template <class F>
  static void forCells(const CellSpan& s, F&& f) {
    for (auto x = s.x0; x <= s.x1; ++x)
      for (auto y = s.y0; y <= s.y1; ++y) f(cellKey(x, y));
  }
  void index(int id) {
    const CellSpan s = span(items[static_cast<std::size_t>(id)].bounds);
    if (!s.small) {
      oversized.push_back(id);
      return;
    }
    forCells(s, [&](std::uint64_t k) { grid[k].push_back(id); });
  }
  void unindex(int id) {
    const CellSpan s = span(items[static_cast<std::size_t>(id)].bounds);
    auto drop = [id](std::vector<int>& v) { v.erase(std::remove(v.begin(), v.end(), id), v.end()); };
    if (!s.small) {
      drop(oversized);
      return;
    }
    forCells(s, [&](std::uint64_t k) { drop(grid[k]); });
  }
  void move(int id, const Pose& to) {
    unindex(id);
    pose(items[static_cast<std::size_t>(id)], to);
    index(id);
  }
  std::vector<int> near(const Bounds& query) {
    std::vector<int> found;
    auto take = [&](int id) {
      if (overlaps(items[static_cast<std::size_t>(id)].bounds, query)) found.push_back(id);
    };
    const CellSpan s = span(query);
    if (s.small) {
      forCells(s, [&](std::uint64_t k) {
        auto it = grid.find(k);
        if (it != grid.end())
          for (int id : it->second) take(id);
      });
      for (int id : oversized) take(id);
    } else {
      for (std::size_t id = 0; id < items.size(); ++id)
        if (!items[id].removed) take(static_cast<int>(id));
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
  }

  // Which side is up decides whether an item carries.
  static void pose(Item& item, const Pose& pose) {
    item.box.centre = pose.position;
    item.box.rotation = pose.rotation;
    item.bounds = boxBounds(item.box);
    item.carries = item.carriesByFace[static_cast<std::size_t>(faceUp(pose.rotation.conjugate().rotate(kWorldUp)))];
  }

  Item makeItem(const Body& body, const Pose& at) {
    Item item;
    item.box.halfExtents = body.box.halfExtents;
    item.carriesByFace = body.carries;
    pose(item, at);
    item.collider = body.collider;
    switch (settings.shape) {
      case CollisionShape::Box: item.kind = ColliderKind::Box; break;
      case CollisionShape::ConvexHull: item.kind = ColliderKind::Hull; break;
      case CollisionShape::Auto: item.kind = body.collider.kind; break;
    }
    // Lying, a round item rests as its hull does (a can's rims, a jar's wider lid), which is
    // how Bullet will see it; standing, the cylinder gives its base several contacts.
    if (item.kind == ColliderKind::Cylinder &&
        std::fabs(at.rotation.rotate(unitAxis(item.collider.axis)).z) < std::sqrt(0.5))
      item.kind = ColliderKind::Hull;
    if (item.kind == ColliderKind::Hull && body.hull.size() < 4) item.kind = ColliderKind::Box;
    if (item.kind == ColliderKind::Hull) {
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
    }
    return item;
  }

  // ODE's cylinder lies along its local Z: this turns Z onto the item's round axis.
  static Quat cylinderTurn(const Item& item) {
    if (item.kind != ColliderKind::Cylinder || item.collider.axis == 2) return {};
    return item.collider.axis == 0 ? Quat::fromAxisAngle({0, 1, 0}, M_PI / 2) : Quat::fromAxisAngle({1, 0, 0}, -M_PI / 2);
  }

  // A fresh geom for an item, posed, in `space` (or none). Its data points at the item, which
  // outlives the geom, for hullManifold and for what supports a candidate.
  dGeomID makeGeom(const Item& item, dSpaceID space) {
    dGeomID g;
    if (item.kind == ColliderKind::Hull) {
      g = dCreateConvex(space, item.planes.data(), static_cast<unsigned>(item.planes.size() / 4), item.points.data(),
                        static_cast<unsigned>(item.points.size() / 3), item.polygons.data());
    } else if (item.kind == ColliderKind::Cylinder) {
      g = dCreateCylinder(space, item.collider.radius, 2 * item.box.halfExtents[item.collider.axis]);
    } else {
      const Vec3& h = item.box.halfExtents;
      g = dCreateBox(space, 2 * h.x, 2 * h.y, 2 * h.z);
    }
    dGeomSetData(g, const_cast<Item*>(&item));
    setGeomPose(g, {item.box.centre, item.box.rotation * cylinderTurn(item)});
    return g;
  }

  // A body whose centre of mass is the item's volume centre; its geom is offset from it so that
  // the geom's pose stays the box's (see boxPose).
  dBodyID makeBody(dGeomID g, const Item& item) {
    dBodyID b = dBodyCreate(world);
    dMass m;
    const Vec3& h = item.box.halfExtents;
    dMassSetBox(&m, settings.density, 2 * h.x, 2 * h.y, 2 * h.z);
    if (m.mass < settings.minimumMass) dMassAdjust(&m, settings.minimumMass);
    dBodySetMass(b, &m);
    dGeomSetBody(g, b);
    setGeomPose(g, {item.box.centre + item.box.rotation.rotate(item.collider.massCentre), item.box.rotation});
    const Quat turn = cylinderTurn(item);
    dQuaternion q{turn.w, turn.x, turn.y, turn.z};
    dGeomSetOffsetQuaternion(g, q);
    const Vec3 back = item.collider.massCentre * -1.0;
    dGeomSetOffsetPosition(g, back.x, back.y, back.z);
    return b;
  }

  // Lends placed item `id`'s geom to `space`, posed where the item is.
  dGeomID lend(int id, dSpaceID space) {
    Item& item = items[static_cast<std::size_t>(id)];
    setGeomPose(item.geom, {item.box.centre, item.box.rotation * cylinderTurn(item)});
    dSpaceAdd(space, item.geom);
    return item.geom;
  }
  // Takes lent geoms back out of their spaces and off their bodies.
  static void takeBack(const std::vector<dGeomID>& lent) {
    for (dGeomID g : lent) {
      dSpaceRemove(dGeomGetSpace(g), g);
      if (dGeomGetBody(g)) dGeomSetBody(g, nullptr);
    }
  }

  // The item's box pose from its body's (see makeBody).
  static Pose boxPose(dBodyID b, const Item& item) {
    const Pose p = bodyPose(b);
    return {p.position - p.rotation.rotate(item.collider.massCentre), p.rotation};
  }

  // libccd gives a hull one contact a pair (one a triangle against a trimesh), on which a resting
  // hull rocks from corner to corner. The rest of the manifold comes from the hull's own corners:
  // the vertices farthest along the contact direction tilted four ways across it, each kept when it
  // reaches the deepest contact's plane and a short ray finds the other surface under it.
  static int hullManifold(dGeomID a, dGeomID b, int n, int limit, std::vector<dContact>& c) {
    const auto hullWithBody = [](dGeomID g) { return dGeomGetClass(g) == dConvexClass && dGeomGetBody(g); };
    dGeomID hull = hullWithBody(a) ? a : (hullWithBody(b) ? b : nullptr);
    if (n < 1 || n > 2 || limit <= n || !hull) return n;
    dGeomID other = hull == a ? b : a;
    int deepest = 0;
    for (int i = 1; i < n; ++i)
      if (c[static_cast<std::size_t>(i)].geom.depth > c[static_cast<std::size_t>(deepest)].geom.depth) deepest = i;
    const dContactGeom base = c[static_cast<std::size_t>(deepest)].geom;
    // Into the other geom: ODE pushes geom a along the normal and b against it.
    const Vec3 normal{base.normal[0], base.normal[1], base.normal[2]};
    const Vec3 into = normal * (hull == a ? -1.0 : 1.0);
    const Item& item = *static_cast<const Item*>(dGeomGetData(hull));
    const dReal* p = dGeomGetPosition(hull);
    dQuaternion q;
    dGeomGetQuaternion(hull, q);
    const Vec3 position{p[0], p[1], p[2]};
    const Quat rotation = normalizedQuat({q[0], q[1], q[2], q[3]});
    std::vector<Vec3> corners;
    double reach = -INFINITY;
    for (std::size_t i = 0; i + 2 < item.points.size(); i += 3) {
      corners.push_back(position + rotation.rotate({item.points[i], item.points[i + 1], item.points[i + 2]}));
      reach = std::max(reach, dot(corners.back(), into));
    }
    // Thin items too: a pencil's face is 5 mm wide, and corners 5 mm apart left it on a line.
    const Vec3& h = item.box.halfExtents;
    const double spacing = std::min(kManifoldSpacing, 0.4 * std::min({h.x, h.y, h.z}));
    const Vec3 t1 = normalized(cross(normal, std::fabs(normal.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
    const Vec3 t2 = cross(normal, t1);
    dGeomID ray = dCreateRay(nullptr, 1.0);
    for (const Vec3& tilt : {t1, t1 * -1.0, t2, t2 * -1.0}) {
      if (n >= limit) break;
      const Vec3 direction = normalized(into + tilt * kManifoldTilt);
      const Vec3* far = &corners.front();
      for (const Vec3& v : corners)
        if (dot(v, direction) > dot(*far, direction)) far = &v;
      const double depth = base.depth - (reach - dot(*far, into));
      if (depth < -kManifoldSlack) continue;  // that side does not touch
      bool fresh = true;
      for (int i = 0; i < n && fresh; ++i)
        fresh = length(*far - Vec3{c[i].geom.pos[0], c[i].geom.pos[1], c[i].geom.pos[2]}) > spacing;
      if (!fresh) continue;
      const Vec3 start = *far - into * kManifoldProbe;
      dGeomRaySetLength(ray, kManifoldProbe + std::max(0.0, depth) + kManifoldSlack);
      dGeomRaySet(ray, start.x, start.y, start.z, into.x, into.y, into.z);
      dContactGeom hit;
      if (dCollide(ray, other, 1, &hit, sizeof(dContactGeom)) < 1) continue;  // nothing under it: an edge
      dContactGeom& k = c[static_cast<std::size_t>(n++)].geom;
      k = base;
      k.pos[0] = far->x;
      k.pos[1] = far->y;
      k.pos[2] = far->z;
      k.depth = std::max(0.0, depth);
    }
    dGeomDestroy(ray);
    return n;
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
      dSpaceCollide2(a, b, data, nearCallback);
      return;
    }
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if ((!ba || !dBodyIsEnabled(ba)) && (!bb || !dBodyIsEnabled(bb))) return;  // nothing awake
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    auto& c = self->scratch;
    // Many contacts keep a box still on a fine trimesh; between two items they only make the
    // LCP ill-conditioned, which lets tall piles sink, so those pairs get a handful.
    const bool furniture = dGeomGetSpace(a) == self->furnitureSpace || dGeomGetSpace(b) == self->furnitureSpace;
    const int limit = furniture ? static_cast<int>(c.size()) : std::min<int>(kItemContacts, static_cast<int>(c.size()));
    const int n = hullManifold(a, b, dCollide(a, b, limit, &c[0].geom, sizeof(dContact)), limit, c);
    for (int i = 0; i < n; ++i) {
      dContact& k = c[static_cast<std::size_t>(i)];
      k.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactRolling;
      k.surface.mu = self->settings.friction;
      k.surface.rho = self->settings.rollingFriction;
      k.surface.soft_erp = 0.4;
      k.surface.soft_cfm = 1e-6;
      self->deepest = std::max(self->deepest, static_cast<double>(k.geom.depth));
      if (self->watched && (ba == self->watched || bb == self->watched)) {
        // Contacts that hold the watched body up: their normal, oriented towards it, points up.
        const double nz = (ba == self->watched ? 1.0 : -1.0) * k.geom.normal[2];
        if (nz > 0.3) {
          self->support.push_back({k.geom.pos[0], k.geom.pos[1]});
          self->supportHeights.push_back(k.geom.pos[2]);
          if (const auto* under = static_cast<const Item*>(dGeomGetData(ba == self->watched ? b : a))) {
            self->supportOnClutter = true;
            self->supportOnNonCarrier |= !under->carries;
          }
        }
      }
      dJointAttach(dJointCreateContact(self->world, self->contacts, &k), ba, bb);
      ++self->stats.contacts;
    }
  }

  void collide() {
    const OdeLocked lock(ode);
    deepest = 0;
    dSpaceCollide(dynamicSpace, this, nearCallback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(dynamicSpace), reinterpret_cast<dGeomID>(furnitureSpace), this, nearCallback);
    if (dSpaceGetNumGeoms(contextSpace) > 0)
      dSpaceCollide2(reinterpret_cast<dGeomID>(dynamicSpace), reinterpret_cast<dGeomID>(contextSpace), this, nearCallback);
  }

  // Steps until every body rests, the first body falls below `giveUpBelow` or is `lost`, or the
  // step limit; returns the steps taken and whether it rested. Rest is judged by drift, not
  // speed: every body stays within restLinear and restAngular times the window of where the
  // window began, for restSteps steps. A thin item's few contacts make its speed flicker about
  // zero while it goes nowhere, and a speed test then never sees it rest.
  std::pair<int, bool> run(const std::vector<dBodyID>& bodies, int maxSteps, double giveUpBelow = -INFINITY,
                           const Context* context = nullptr, const PhysicsWorld::LostTest& lost = {},
                           bool* wasLost = nullptr) {
    // QuickStep shuffles constraints with ODE's global generator: reseed it, so that a settle
    // depends on its inputs alone, and hold it for the whole settle, so that one running at the
    // same time in another world (another call, another thread) cannot draw from it meanwhile.
    static std::mutex generator;
    const std::lock_guard<std::mutex> hold(generator);
    dRandSetSeed(1);
    const double window = settings.restSteps * settings.timeStep;
    const double drift = settings.restLinear * window, turn = settings.restAngular * window;
    std::vector<Pose> anchors(bodies.size());
    int calm = 0, step = 0;
    for (; step < maxSteps; ++step) {
      checkCancelled(context);  // a step on a fine trimesh can take tens of milliseconds
      collide();
      // QuickStep, not dWorldStep: the exact LCP fails on the redundant contacts of piles
      // ("LCP internal error") and its garbage lets whole piles sink through furniture.
      {
        const OdeLocked lock(ode);
        dWorldQuickStep(world, settings.timeStep);
      }
      dJointGroupEmpty(contacts);
      if (!bodies.empty() && dBodyGetPosition(bodies[0])[2] < giveUpBelow) return {step + 1, false};
      if (lost && !bodies.empty() && step % kLostEvery == kLostEvery - 1) {
        const dReal* c = dBodyGetPosition(bodies[0]);
        if (lost({c[0], c[1], c[2]})) {
          if (wasLost) *wasLost = true;
          return {step + 1, false};
        }
      }
      bool still = calm > 0;
      for (std::size_t k = 0; still && k < bodies.size(); ++k) {
        const Pose now = bodyPose(bodies[k]);
        still = length(now.position - anchors[k].position) <= drift && now.rotation.angleTo(anchors[k].rotation) <= turn;
      }
      if (!still) {
        for (std::size_t k = 0; k < bodies.size(); ++k) anchors[k] = bodyPose(bodies[k]);
        calm = 0;
      }
      if (++calm > settings.restSteps) return {step + 1, true};
    }
    return {step, false};
  }

  // Ends a settle: lent geoms go back, the candidate's geom and every body are destroyed.
  static void release(std::vector<dGeomID>& lent, dGeomID own, std::vector<dBodyID>& bodies) {
    takeBack(lent);
    if (own) dGeomDestroy(own);
    for (dBodyID b : bodies) dBodyDestroy(b);
    lent.clear();
    bodies.clear();
  }
};

PhysicsWorld::PhysicsWorld(const std::vector<SceneObject>& furniture, const PhysicsSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  initPhysicsForThread();
  Impl& w = *impl_;
  w.settings = settings;
  const OdeCall call(w.ode);
  if (!(settings.timeStep > 0) || settings.maxSteps < 1 || settings.contactsPerPair < 1 ||
      !(settings.gridCell > 0) || !std::isfinite(settings.gridCell))
    throw InvalidInput("physics settings: time step, step limit, contacts per pair and grid cell must be positive");
  w.world = dWorldCreate();
  dWorldSetGravity(w.world, 0, 0, -9.81);
  dWorldSetERP(w.world, 0.4);
  dWorldSetCFM(w.world, 1e-6);
  dWorldSetContactSurfaceLayer(w.world, 0.0002);
  dWorldSetContactMaxCorrectingVel(w.world, 0.2);
  dWorldSetAngularDamping(w.world, settings.angularDamping);
  dWorldSetQuickStepNumIterations(w.world, settings.solverIterations);
  w.furnitureSpace = dSimpleSpaceCreate(nullptr);
  w.dynamicSpace = dHashSpaceCreate(nullptr);
  w.contextSpace = dHashSpaceCreate(nullptr);
  w.contacts = dJointGroupCreate(0);
  w.scratch.resize(static_cast<std::size_t>(settings.contactsPerPair));
  for (const SceneObject& o : furniture) {
    const std::vector<Triangle> tris = o.mesh.triangles.empty() ? triangulate(o.mesh) : o.mesh.triangles;
    if (tris.empty()) continue;
    // Only the vertices the triangles use: ODE asserts that a trimesh has no more vertices than
    // edges, which loose vertices, or triangles covering part of the polygons, break.
    std::vector<dTriIndex> slot(o.mesh.vertices.size(), std::numeric_limits<dTriIndex>::max());
    std::vector<double> v;
    std::vector<dTriIndex> idx;
    idx.reserve(tris.size() * 3);
    for (const Triangle& t : tris)
      for (const auto corner : t) {
        dTriIndex& s = slot.at(static_cast<std::size_t>(corner));
        if (s == std::numeric_limits<dTriIndex>::max()) {
          s = static_cast<dTriIndex>(v.size() / 3);
          const Vec3& p = o.mesh.vertices[static_cast<std::size_t>(corner)];
          v.insert(v.end(), {p.x, p.y, p.z});
        }
        idx.push_back(s);
      }
    const int vertexCount = static_cast<int>(v.size() / 3);
    w.meshVertices.push_back(std::move(v));
    w.meshIndices.push_back(std::move(idx));
    dTriMeshDataID data = dGeomTriMeshDataCreate();
    w.meshData.push_back(data);
    dGeomTriMeshDataBuildDouble(data, w.meshVertices.back().data(), 3 * sizeof(double), vertexCount,
                                w.meshIndices.back().data(), static_cast<int>(w.meshIndices.back().size()),
                                3 * sizeof(dTriIndex));
    // Convex-trimesh collision (libccd) needs the face angles.
    dGeomTriMeshDataPreprocess2(data, 1u << dTRIDATAPREPROCESS_BUILD_FACE_ANGLES, nullptr);
    dCreateTriMesh(w.furnitureSpace, data, nullptr, nullptr, nullptr);
  }
}

PhysicsWorld::~PhysicsWorld() = default;

namespace {


// How far p lies inside the span of the support points along a lying cylinder's axis (its
// horizontal part): a round item resting on a line rests when its centre is well within it.
// 0 when the axis stands up.
double lineMargin(const std::vector<std::array<double, 2>>& points, const std::array<double, 2>& p, const Vec3& axis) {
  const double h = std::hypot(axis.x, axis.y);
  if (points.size() < 2 || h < 0.98) return 0;  // tilted more than about 11 degrees
  const double ux = axis.x / h, uy = axis.y / h;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& q : points) {
    const double t = (q[0] - p[0]) * ux + (q[1] - p[1]) * uy;
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return std::min(-lo, hi);
}

}  // namespace

SettleResult PhysicsWorld::settle(const Body& spawn, double giveUpBelow, const Context* cancel, const LostTest& lost) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  initPhysicsForThread();
  const Bounds spawnBounds = boxBounds(spawn.box);
  // Items the candidate may touch take part; those just beyond hold them up as static context.
  Bounds reach = expanded(spawnBounds, w.settings.wakeMargin);
  reach.min.z -= spawn.box.halfExtents.x + spawn.box.halfExtents.y + spawn.box.halfExtents.z;
  std::vector<int> woken = w.near(reach);
  // Deep in a pile, items are held by those above them: they are context, not part of the settle.
  woken.erase(std::remove_if(woken.begin(), woken.end(),
                             [&](int id) {
                               return w.items[static_cast<std::size_t>(id)].bounds.max.z <
                                      spawnBounds.min.z - w.settings.wakeDepth;
                             }),
              woken.end());
  // Context reaches as far as anything moving can: a woken item, or the candidate tipping over.
  double largest = 2.0 * length(spawn.box.halfExtents);
  for (int id : woken) largest = std::max(largest, w.items[static_cast<std::size_t>(id)].bounds.diagonal());
  const std::vector<int> context = w.near(expanded(reach, largest + w.settings.wakeMargin));

  std::vector<dGeomID> lent;
  std::vector<dBodyID> bodies;
  const Impl::Item candidate = w.makeItem(spawn, {spawn.box.centre, spawn.box.rotation});
  const dGeomID own = w.makeGeom(candidate, w.dynamicSpace);
  bodies.push_back(w.makeBody(own, candidate));
  for (int id : woken) {
    lent.push_back(w.lend(id, w.dynamicSpace));
    bodies.push_back(w.makeBody(lent.back(), w.items[static_cast<std::size_t>(id)]));
  }
  for (int id : context)
    if (!std::binary_search(woken.begin(), woken.end(), id)) lent.push_back(w.lend(id, w.contextSpace));

  SettleResult result;
  std::pair<int, bool> ran;
  try {
    ran = w.run(bodies, w.settings.maxSteps, giveUpBelow, cancel, lost, &result.lost);
  } catch (const Cancelled&) {
    dJointGroupEmpty(w.contacts);
    Impl::release(lent, own, bodies);  // the snapshot itself was never touched
    throw;
  }
  const auto [steps, rested] = ran;
  result.steps = steps;
  result.rested = rested;
  ++w.stats.settles;
  w.stats.steps += steps;
  w.stats.bodySteps += static_cast<std::int64_t>(bodies.size()) * steps;
  w.stats.woken += static_cast<std::int64_t>(woken.size());
  w.stats.context += static_cast<std::int64_t>(lent.size() + 1 - bodies.size());
  w.stats.unrested += rested ? 0 : 1;
  w.watched = bodies[0];
  w.support.clear();
  w.supportHeights.clear();
  w.supportOnClutter = w.supportOnNonCarrier = false;
  w.collide();  // contacts of the final state, for penetration and support
  w.watched = nullptr;
  dJointGroupEmpty(w.contacts);
  result.pose = Impl::boxPose(bodies[0], candidate);
  {
    const dReal* c = dBodyGetPosition(bodies[0]);
    result.supportMargin = convexHullMargin2D(w.support, {c[0], c[1]});
    double lowest = INFINITY;
    for (double z : w.supportHeights) lowest = std::min(lowest, z);
    result.supportHeight = std::isfinite(lowest) ? c[2] - lowest : 0;
    if (candidate.collider.mayLie) {
      result.lineMargin =
          lineMargin(w.support, {c[0], c[1]}, result.pose.rotation.rotate(unitAxis(candidate.collider.axis)));
    }
  }
  result.onClutter = w.supportOnClutter;
  result.onNonCarrier = w.supportOnNonCarrier;
  result.penetration = w.deepest;
  result.woken = woken;
  for (std::size_t k = 0; k < woken.size(); ++k) {
    const auto& item = w.items[static_cast<std::size_t>(woken[k])];
    const Pose after = Impl::boxPose(bodies[k + 1], item);
    result.wokenPoses.push_back(after);
    result.moved.push_back({length(after.position - item.box.centre), after.rotation.angleTo(item.box.rotation)});
  }
  Impl::release(lent, own, bodies);  // the snapshot itself was never touched
  return result;
}

void PhysicsWorld::remove(int id) {
  Impl& w = *impl_;
  Impl::Item& item = w.items.at(static_cast<std::size_t>(id));
  if (item.removed) return;
  w.unindex(id);
  item.removed = true;
  dGeomDestroy(item.geom);
  item.geom = nullptr;
}

int PhysicsWorld::commit(const Body& spawn, const SettleResult& settled) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  for (std::size_t k = 0; k < settled.woken.size(); ++k) w.move(settled.woken[k], settled.wokenPoses[k]);
  w.items.push_back(w.makeItem(spawn, settled.pose));
  w.items.back().geom = w.makeGeom(w.items.back(), nullptr);
  const int id = static_cast<int>(w.items.size() - 1);
  w.index(id);
  return id;
}

namespace {

// Distance along a downward ray from `origin` to an oriented box (slab test), or +infinity.
double downwardHit(const Vec3& origin, const OrientedBox& box) {
  const Vec3 d{0, 0, -1};
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const Vec3 axis = box.axis(i);
    const double e = dot(axis, box.centre - origin), f = dot(axis, d), h = box.halfExtents[i];
    if (std::fabs(f) < 1e-12) {
      if (std::fabs(e) > h) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (e - h) / f, b = (e + h) / f;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace

double PhysicsWorld::placedSurfaceBelow(double x, double y, double top, double bottom, bool* carries) {
  Impl& w = *impl_;
  const double reach = top - bottom;
  if (!(reach > 0)) return -std::numeric_limits<double>::infinity();
  Bounds column;
  column.extend({x, y, bottom});
  column.extend({x, y, top});
  double nearest = std::numeric_limits<double>::infinity();
  for (int id : w.near(column)) {
    const auto& item = w.items[static_cast<std::size_t>(id)];
    const double d = downwardHit({x, y, top}, item.box);
    if (d < nearest) {
      nearest = d;
      if (carries) *carries = item.carries;
    }
  }
  return nearest <= reach ? top - nearest : -std::numeric_limits<double>::infinity();
}

namespace {

// The XY convex hull of a box's corners, counter-clockwise.
std::vector<std::array<double, 2>> footprintHull(const OrientedBox& box) {
  std::vector<std::array<double, 2>> p;
  for (const Vec3& c : box.corners()) p.push_back({c.x, c.y});
  return convexHull2D(std::move(p));
}

// Separating-axis test of two convex polygons.
bool polygonsOverlap(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b) {
  for (const auto* poly : {&a, &b}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const auto& p = (*poly)[i];
      const auto& q = (*poly)[(i + 1) % poly->size()];
      const double nx = q[1] - p[1], ny = p[0] - q[0];
      double minA = INFINITY, maxA = -INFINITY, minB = INFINITY, maxB = -INFINITY;
      for (const auto& v : a) {
        minA = std::min(minA, nx * v[0] + ny * v[1]);
        maxA = std::max(maxA, nx * v[0] + ny * v[1]);
      }
      for (const auto& v : b) {
        minB = std::min(minB, nx * v[0] + ny * v[1]);
        maxB = std::max(maxB, nx * v[0] + ny * v[1]);
      }
      if (maxA <= minB || maxB <= minA) return false;
    }
  }
  return true;
}

}  // namespace

double PhysicsWorld::highestItemUnder(const OrientedBox& box, double ceiling, bool* carries) {
  Impl& w = *impl_;
  Bounds column = boxBounds(box);
  column.min.z = -INFINITY;
  column.max.z = ceiling;
  const auto mine = footprintHull(box);
  double top = -INFINITY;
  for (int id : w.near(column)) {
    const auto& item = w.items[static_cast<std::size_t>(id)];
    if (item.bounds.max.z > ceiling || item.bounds.max.z <= top) continue;
    if (polygonsOverlap(mine, footprintHull(item.box))) {
      top = item.bounds.max.z;
      if (carries) *carries = item.carries;
    }
  }
  return top;
}

double PhysicsWorld::contactDepth(int id, const Vec3& offset) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  Impl::Item shifted = w.items.at(static_cast<std::size_t>(id));
  shifted.box.centre = shifted.box.centre + offset;
  dGeomID probe = w.makeGeom(shifted, nullptr);
  double deepest = -1;
  auto touch = [&](dGeomID other) {
    const int n = dCollide(probe, other, static_cast<int>(w.scratch.size()), &w.scratch[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) deepest = std::max(deepest, static_cast<double>(w.scratch[static_cast<std::size_t>(i)].geom.depth));
  };
  for (int i = 0; i < dSpaceGetNumGeoms(w.furnitureSpace); ++i) touch(dSpaceGetGeom(w.furnitureSpace, i));
  for (int other : w.near(expanded(boxBounds(shifted.box), 0.01))) {
    if (other == id) continue;
    const Impl::Item& o = w.items[static_cast<std::size_t>(other)];
    setGeomPose(o.geom, {o.box.centre, o.box.rotation * Impl::cylinderTurn(o)});
    touch(o.geom);
  }
  dGeomDestroy(probe);
  return deepest;
}

const PhysicsStats& PhysicsWorld::stats() const { return impl_->stats; }
std::size_t PhysicsWorld::itemCount() const { return impl_->items.size(); }
Pose PhysicsWorld::itemPose(int id) const { return poseOf(impl_->items.at(static_cast<std::size_t>(id)).box); }
const OrientedBox& PhysicsWorld::itemBox(int id) const { return impl_->items.at(static_cast<std::size_t>(id)).box; }

std::vector<int> PhysicsWorld::finalSettle(double seconds, double tolerance, const Context* context) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  initPhysicsForThread();
  std::vector<dGeomID> lent;
  std::vector<dBodyID> bodies;
  std::vector<int> ids;  // of the items in the settle, in order
  for (std::size_t i = 0; i < w.items.size(); ++i) {
    const auto& item = w.items[i];
    if (item.removed) continue;
    ids.push_back(static_cast<int>(i));
    lent.push_back(w.lend(static_cast<int>(i), w.dynamicSpace));
    bodies.push_back(w.makeBody(lent.back(), item));
    // Items at rest are put to sleep (ODE's auto-disable, on the speed averaged over the rest
    // window) and cost nothing until something moving touches them and ODE wakes them.
    dBodyID b = bodies.back();
    dBodySetAutoDisableFlag(b, 1);
    dBodySetAutoDisableLinearThreshold(b, w.settings.restLinear);
    dBodySetAutoDisableAngularThreshold(b, w.settings.restAngular);
    dBodySetAutoDisableAverageSamplesCount(b, static_cast<unsigned>(w.settings.restSteps));
    dBodySetAutoDisableSteps(b, w.settings.restSteps);
    dBodySetAutoDisableTime(b, 0);
  }
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / w.settings.timeStep)));
  try {
    w.run(bodies, steps, -INFINITY, context);
  } catch (const Cancelled&) {
    dJointGroupEmpty(w.contacts);
    Impl::release(lent, nullptr, bodies);  // the placed items keep their poses from before the settle
    throw;
  }
  std::vector<int> moved;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int id = ids[k];
    const Pose after = Impl::boxPose(bodies[k], w.items[static_cast<std::size_t>(id)]);
    if (length(after.position - w.items[static_cast<std::size_t>(id)].box.centre) > tolerance) moved.push_back(id);
    w.move(id, after);
  }
  Impl::release(lent, nullptr, bodies);
  return moved;
}

}  // namespace clutter
