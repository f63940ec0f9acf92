#include "physics.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>
#include <set>
#include <unordered_map>
#include <utility>

#include "clutter/errors.h"
#include "hull.h"
#include "physics_parts.h"

namespace clutter {

namespace {

// What an ODE error does to the world whose call is under way on this thread (see OdeCall). ODE
// locks a space while it collides it and cannot destroy a locked space, nor take a geom out of one
// or off its body, without raising again, which inside a destructor ends the process. An error
// unwound mid-collide leaves those spaces locked for good: they are leaked, with their geoms, and
// the world when a body's geom is among them; everything else is destroyed as usual. An error
// mid-step leaks the world and its bodies alone.
struct OdeState {
  std::vector<dSpaceID> colliding;  // spaces inside a collide now, innermost last
  bool stepping = false;
  std::vector<dSpaceID> locked;  // left locked by an error
  bool stepBroken = false;       // an error came mid-step
  bool isLocked(dSpaceID s) const { return s && std::find(locked.begin(), locked.end(), s) != locked.end(); }
};
thread_local OdeState* odeCaller = nullptr;

[[noreturn]] void odeFailure(int errnum, const char* msg, va_list ap) {
  if (odeCaller) {
    odeCaller->locked.insert(odeCaller->locked.end(), odeCaller->colliding.begin(), odeCaller->colliding.end());
    odeCaller->stepBroken |= odeCaller->stepping;
  }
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

// Marks the space ODE locks for the length of a collide.
class OdeColliding {
 public:
  OdeColliding(OdeState& state, dSpaceID space) : state_(state) { state_.colliding.push_back(space); }
  ~OdeColliding() { state_.colliding.pop_back(); }
  OdeColliding(const OdeColliding&) = delete;
  OdeColliding& operator=(const OdeColliding&) = delete;

 private:
  OdeState& state_;
};

// The space dSpaceCollide2 locks, of two top-level spaces: it tests the geoms of the one with
// fewer against the other, which it locks.
dSpaceID lockedByCollide2(dSpaceID a, dSpaceID b) { return dSpaceGetNumGeoms(a) < dSpaceGetNumGeoms(b) ? b : a; }

// Marks a step for the length of it.
struct OdeStepping {
  explicit OdeStepping(OdeState& state) : state_(state) { state_.stepping = true; }
  ~OdeStepping() { state_.stepping = false; }
  OdeStepping(const OdeStepping&) = delete;
  OdeStepping& operator=(const OdeStepping&) = delete;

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

using detail::bodyPose;
using detail::boxBounds;
using detail::boxPose;
using detail::expanded;
using detail::geomPose;
using detail::makeBody;
using detail::makeGeom;
using detail::makeItem;
using detail::poseOf;
using detail::setGeomPose;

constexpr int kItemContacts = 4;
constexpr int kProgressEvery = 8;  // steps between progress reports of a final settle, which steps every item
constexpr int kLostEvery = 8;      // steps between asking a settle's `lost` test: it may cost a polygon test
// Steps between asking a settle's `refused` test (each ask collides once more), the asks in a row
// that must say refused, and from what share of the step limit on. On the shop at 1,000 asked
// (seed 1), of the settles refused so from 60% of the limit, 4 in 885 came to rest acceptably when
// left to run, and they took 15% of the settles' steps. From half the limit, 14 in 964 and 22%,
// and the searches an item rose on seed 2 (1.75 to 1.83; from 60%, 1.74).
constexpr int kRefusedEvery = 16;
constexpr int kRefusedInARow = 2;
constexpr int kRefusedFromPercent = 60;
constexpr double kLevelCos = 0.999;  // a furniture triangle whose normal is this near up is level
// A contact whose normal points down more steeply than this (its z, of a unit normal) presses
// from above: a beam's edge over a round item's shoulder (see Placer's kWedgeGap), not a wall
// beside it, which pushes level.
constexpr double kPressedSlope = 0.25;

// The world: the furniture's trimeshes, the placed items (the base) and what one settle steps.
struct PhysicsWorld::Impl : detail::PlacedItems {
  using Item = detail::PlacedItem;
  ~Impl() {
    // See OdeState for what an error leaves that cannot be destroyed.
    const auto freeable = [&](dGeomID g) { return !ode.isLocked(dGeomGetSpace(g)); };
    for (Item& item : items)
      if (item.geom && freeable(item.geom)) dGeomDestroy(item.geom);
    bool bodiesHeld = ode.stepBroken;  // a body whose geom stays in a locked space
    for (dSpaceID s : ode.locked)
      for (int i = 0; i < dSpaceGetNumGeoms(s) && !bodiesHeld; ++i) bodiesHeld = dGeomGetBody(dSpaceGetGeom(s, i));
    for (dSpaceID s : {contextSpace, dynamicSpace})
      if (s && !ode.isLocked(s)) dSpaceDestroy(s);
    if (furnitureSpace && !ode.isLocked(furnitureSpace)) {
      dSpaceDestroy(furnitureSpace);  // destroys the trimesh geoms it holds
      for (dTriMeshDataID d : meshes.data) dGeomTriMeshDataDestroy(d);
    }
    if (!world) return;
    if (bodiesHeld) {
      if (!ode.stepBroken) dWorldCleanupWorkingMemory(world);  // the step memory, idle between steps
      return;
    }
    if (contacts) dJointGroupDestroy(contacts);
    dWorldDestroy(world);
  }
  OdeState ode;
  PhysicsSettings settings;
  dWorldID world = nullptr;
  dSpaceID furnitureSpace = nullptr, dynamicSpace = nullptr, contextSpace = nullptr;
  dJointGroupID contacts = nullptr;
  detail::FurnitureMeshes meshes;
  // The edges of the furniture's triangles that face up, each once, binned
  // in plan so that a query reads only the cells near its points.
  struct LevelEdge {
    std::array<double, 2> a, b;
    double z;
  };
  static constexpr double kEdgeCell = 0.1;  // m
  std::vector<LevelEdge> levelEdges;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> edgeCells;
  static std::int64_t cellOf(double v) { return static_cast<std::int64_t>(std::floor(v / kEdgeCell)); }
  static std::int64_t cellKey(std::int64_t ix, std::int64_t iy) { return ix * 4294967296LL + (iy & 0xffffffffLL); }
  // An edge crossing more cells than this is kept in longEdges, which every query reads: binned
  // over its bounds, one flat triangle of 400 m took 2.9 s to bin, and a fuzzed scene may be
  // kilometres across.
  static constexpr std::int64_t kMaxEdgeCells = 4096;
  std::vector<std::size_t> longEdges;
  // Calls f(edge id) for the edges in the cells that [x0, x1] x [y0, y1] touches, some more than once.
  template <class F>
  void visitEdgeCells(double x0, double x1, double y0, double y1, F&& f) const {
    for (std::size_t id : longEdges) f(id);
    for (std::int64_t ix = cellOf(x0); ix <= cellOf(x1); ++ix)
      for (std::int64_t iy = cellOf(y0); iy <= cellOf(y1); ++iy)
        if (const auto cell = edgeCells.find(cellKey(ix, iy)); cell != edgeCells.end())
          for (std::size_t id : cell->second) f(id);
  }
  // Bins the edge in the cells it crosses: per column of cells, the rows its span there covers.
  void addLevelEdge(const LevelEdge& e) {
    const std::size_t id = levelEdges.size();
    levelEdges.push_back(e);
    const auto [a, b] = e.a[0] <= e.b[0] ? std::pair{e.a, e.b} : std::pair{e.b, e.a};
    const std::int64_t c0 = cellOf(a[0]), c1 = cellOf(b[0]);
    const double dx = b[0] - a[0];
    const auto yAt = [&](double x) {
      return dx > 0 ? a[1] + (b[1] - a[1]) * std::clamp((x - a[0]) / dx, 0.0, 1.0) : a[1];
    };
    if (c1 - c0 >= kMaxEdgeCells) {
      longEdges.push_back(id);
      return;
    }
    std::vector<std::int64_t> cells;
    for (std::int64_t ix = c0; ix <= c1; ++ix) {
      const double ya = ix == c0 ? a[1] : yAt(static_cast<double>(ix) * kEdgeCell);
      const double yb = ix == c1 ? b[1] : yAt(static_cast<double>(ix + 1) * kEdgeCell);
      for (std::int64_t iy = cellOf(std::min(ya, yb)); iy <= cellOf(std::max(ya, yb)); ++iy) {
        if (static_cast<std::int64_t>(cells.size()) >= kMaxEdgeCells) {
          longEdges.push_back(id);
          return;
        }
        cells.push_back(cellKey(ix, iy));
      }
    }
    for (std::int64_t key : cells) edgeCells[key].push_back(id);
  }

  PhysicsStats stats;
  std::int64_t awakeSteps = 0;  // bodies awake, summed over the steps of the last run()
  // Per-step collision state.
  std::vector<dContact> scratch;
  double deepest = 0;
  dBodyID watched = nullptr;  // the body whose supporting contacts are recorded
  std::vector<std::array<double, 2>> support;
  std::vector<double> supportHeights;
  bool supportOnClutter = false, supportOnNonCarrier = false;

  // Lends placed item `id`'s geom to `space`, posed where the item is.
  dGeomID lend(int id, dSpaceID space) {
    Item& item = items[static_cast<std::size_t>(id)];
    setGeomPose(item.geom, geomPose(item));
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

  // The placed items a settle from `box` takes part with: those it may touch wake as bodies;
  // those just beyond hold them up as static context. Both sorted.
  void participants(const OrientedBox& box, std::vector<int>& woken, std::vector<int>& context) {
    const Bounds spawnBounds = boxBounds(box);
    Bounds reach = expanded(spawnBounds, settings.wakeMargin);
    reach.min.z -= box.halfExtents.x + box.halfExtents.y + box.halfExtents.z;
    woken = near(reach);
    // Deep in a pile, items are held by those above them: they are context, not part of the settle.
    woken.erase(std::remove_if(woken.begin(), woken.end(),
                               [&](int id) {
                                 return items[static_cast<std::size_t>(id)].bounds.max.z <
                                        spawnBounds.min.z - settings.wakeDepth;
                               }),
                woken.end());
    // Context reaches as far as anything moving can: a woken item, or the candidate tipping over.
    double largest = 2.0 * length(box.halfExtents);
    for (int id : woken) largest = std::max(largest, items[static_cast<std::size_t>(id)].bounds.diagonal());
    context = near(expanded(reach, largest + settings.wakeMargin));
  }
  // The contacts of the final state, for the candidate's penetration and support.
  void readFinalContacts(dBodyID body, const Item& candidate, SettleResult& result);

  // Both are geoms: the three spaces are top level and hold geoms only (none holds a space).
  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if ((!ba || !dBodyIsEnabled(ba)) && (!bb || !dBodyIsEnabled(bb))) return;  // nothing awake
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    auto& c = self->scratch;
    // Many contacts keep a box still on a fine trimesh; between two items they only make the
    // LCP ill-conditioned, which lets tall piles sink, so those pairs get a handful.
    const bool furniture = dGeomGetSpace(a) == self->furnitureSpace || dGeomGetSpace(b) == self->furnitureSpace;
    const int limit = furniture ? static_cast<int>(c.size()) : std::min<int>(kItemContacts, static_cast<int>(c.size()));
    const int n = detail::hullManifold(a, b, dCollide(a, b, limit, &c[0].geom, sizeof(dContact)), limit, c);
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
    deepest = 0;
    {
      const OdeColliding lock(ode, dynamicSpace);
      dSpaceCollide(dynamicSpace, this, nearCallback);
    }
    for (dSpaceID other : {furnitureSpace, contextSpace}) {
      if (other == contextSpace && dSpaceGetNumGeoms(contextSpace) == 0) continue;
      const OdeColliding lock(ode, lockedByCollide2(dynamicSpace, other));
      dSpaceCollide2(reinterpret_cast<dGeomID>(dynamicSpace), reinterpret_cast<dGeomID>(other), this, nearCallback);
    }
  }

  // Steps until every body rests, the first body falls below `giveUpBelow` or is `lost`, or the
  // step limit; returns the steps taken and whether it rested. Rest is judged by drift, not
  // speed: every body stays within restLinear and restAngular times the window of where the
  // window began, for restSteps steps. A thin item's few contacts make its speed flicker about
  // zero while it goes nowhere, and a speed test then never sees it rest.
  std::pair<int, bool> run(const std::vector<dBodyID>& bodies, int maxSteps, double giveUpBelow = -INFINITY,
                           const Context* context = nullptr, const PhysicsWorld::LostTest& lost = {},
                           bool* wasLost = nullptr, Context* progress = nullptr,
                           const std::function<bool()>& refused = {}) {
    // QuickStep shuffles constraints with ODE's global generator: reseed it, so that a settle
    // depends on its inputs alone, and hold it for the whole settle, so that one running at the
    // same time in another world (another call, another thread) cannot draw from it meanwhile.
    static std::mutex generator;
    const std::lock_guard<std::mutex> hold(generator);
    dRandSetSeed(1);
    const double window = settings.restSteps * settings.timeStep;
    const double drift = settings.restLinear * window, turn = settings.restAngular * window;
    std::vector<Pose> anchors(bodies.size());
    int calm = 0, step = 0, refusals = 0;
    awakeSteps = 0;
    for (; step < maxSteps; ++step) {
      checkCancelled(context);  // a step on a fine trimesh can take tens of milliseconds
      if (progress && step % kProgressEvery == 0) progress->setProgress(static_cast<double>(step) / maxSteps);
      collide();
      // QuickStep, not dWorldStep: the exact LCP fails on the redundant contacts of piles
      // ("LCP internal error") and its garbage lets whole piles sink through furniture.
      {
        const OdeStepping lock(ode);
        dWorldQuickStep(world, settings.timeStep);
      }
      dJointGroupEmpty(contacts);
      for (dBodyID b : bodies) awakeSteps += dBodyIsEnabled(b);
      if (!bodies.empty() && dBodyGetPosition(bodies[0])[2] < giveUpBelow) return {step + 1, false};
      if (lost && !bodies.empty() && step % kLostEvery == kLostEvery - 1) {
        const dReal* c = dBodyGetPosition(bodies[0]);
        if (lost({c[0], c[1], c[2]})) {
          if (wasLost) *wasLost = true;
          return {step + 1, false};
        }
      }
      // Asked from just under one ask before kRefusedFromPercent of the limit.
      if (refused && (step + 1) % kRefusedEvery == 0 &&
          100 * (step + 1 + kRefusedEvery) > kRefusedFromPercent * maxSteps) {
        refusals = refused() ? refusals + 1 : 0;
        if (refusals >= kRefusedInARow && 100 * (step + 1) >= kRefusedFromPercent * maxSteps) return {step + 1, false};
      }
      bool still = calm > 0;
      for (std::size_t k = 0; still && k < bodies.size(); ++k) {
        const Pose now = bodyPose(bodies[k]);
        still =
            length(now.position - anchors[k].position) <= drift && now.rotation.angleTo(anchors[k].rotation) <= turn;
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
  if (!(settings.timeStep > 0) || settings.maxSteps < 1 || settings.crowdedSteps < 1 || settings.contactsPerPair < 1 ||
      !(settings.gridCell > 0) || !std::isfinite(settings.gridCell))
    throw InvalidInput("physics settings: time step, step limits, contacts per pair and grid cell must be positive");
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
  w.gridCell = settings.gridCell;
  for (const SceneObject& o : furniture) detail::addFurnitureMesh(o, w.meshes, w.furnitureSpace);
  for (std::size_t m = 0; m < w.meshes.vertices.size(); ++m) {
    const std::vector<double>& v = w.meshes.vertices[m];
    const std::vector<dTriIndex>& idx = w.meshes.indices[m];
    const auto at = [&](dTriIndex i) { return Vec3{v[3 * i], v[3 * i + 1], v[3 * i + 2]}; };
    std::set<std::pair<dTriIndex, dTriIndex>> seen;  // an edge of two triangles is one edge
    for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
      const Vec3 p[3] = {at(idx[t]), at(idx[t + 1]), at(idx[t + 2])};
      const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
      if (!(n.z > kLevelCos * length(n))) continue;
      for (int k = 0; k < 3; ++k) {
        const dTriIndex i = idx[t + k], j = idx[t + (k + 1) % 3];
        if (!seen.insert({std::min(i, j), std::max(i, j)}).second) continue;
        const Vec3 a = p[k], b = p[(k + 1) % 3];
        w.addLevelEdge({{a.x, a.y}, {b.x, b.y}, (a.z + b.z) / 2});
      }
    }
  }
}

bool PhysicsWorld::nearLevelEdge(const std::vector<std::array<double, 2>>& points, double height, double band,
                                 double within) const {
  bool near = false;
  for (const auto& q : points)
    impl_->visitEdgeCells(q[0] - within, q[0] + within, q[1] - within, q[1] + within, [&](std::size_t id) {
      const Impl::LevelEdge& e = impl_->levelEdges[id];
      if (near || std::fabs(e.z - height) > band) return;
      const double ex = e.b[0] - e.a[0], ey = e.b[1] - e.a[1], len2 = ex * ex + ey * ey;
      const double px = q[0] - e.a[0], py = q[1] - e.a[1];
      const double t = len2 > 0 ? std::clamp((px * ex + py * ey) / len2, 0.0, 1.0) : 0.0;
      near = std::hypot(px - t * ex, py - t * ey) < within;
    });
  return near;
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::Impl::readFinalContacts(dBodyID body, const Item& candidate, SettleResult& result) {
  watched = body;
  support.clear();
  supportHeights.clear();
  supportOnClutter = supportOnNonCarrier = false;
  collide();
  watched = nullptr;
  dJointGroupEmpty(contacts);
  result.pose = boxPose(body, candidate);
  const dReal* c = dBodyGetPosition(body);
  result.supportMargin = convexHullMargin2D(support, {c[0], c[1]});
  double lowest = INFINITY;
  for (double z : supportHeights) lowest = std::min(lowest, z);
  result.supportHeight = std::isfinite(lowest) ? c[2] - lowest : 0;
  if (candidate.collider.mayLie)
    result.lineMargin =
        lineMargin2D(support, {c[0], c[1]}, result.pose.rotation.rotate(unitAxis(candidate.collider.axis)));
  result.onClutter = supportOnClutter;
  result.onNonCarrier = supportOnNonCarrier;
}

SettleResult PhysicsWorld::settle(const Body& spawn, double giveUpBelow, const Context* cancel, const LostTest& lost,
                                  const RefusedTest& refused) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  initPhysicsForThread();
  std::vector<int> woken, context;
  w.participants(spawn.box, woken, context);

  std::vector<dGeomID> lent;
  std::vector<dBodyID> bodies;
  const Impl::Item candidate = makeItem(spawn, {spawn.box.centre, spawn.box.rotation}, w.settings.shape);
  const dGeomID own = makeGeom(candidate, w.dynamicSpace);
  bodies.push_back(makeBody(w.world, w.settings, own, candidate));
  for (int id : woken) {
    lent.push_back(w.lend(id, w.dynamicSpace));
    bodies.push_back(makeBody(w.world, w.settings, lent.back(), w.items[static_cast<std::size_t>(id)]));
    // It lies at rest as committed: asleep, it is neither stepped nor collided with what holds it
    // until something moving touches it and ODE wakes it (unlike sleeping once at rest, which
    // froze items mid-slide: d6dac86). Shop at 1,000 (seed 1): 10.1 contacts a step, now 5.7.
    dBodyDisable(bodies.back());
  }
  for (int id : context)
    if (!std::binary_search(woken.begin(), woken.end(), id)) lent.push_back(w.lend(id, w.contextSpace));

  SettleResult result;
  std::function<bool()> refusedNow;
  if (refused)
    refusedNow = [&] {
      SettleResult now;
      w.readFinalContacts(bodies[0], candidate, now);
      now.penetration = w.deepest;
      return refused(now);
    };
  std::pair<int, bool> ran;
  try {
    ran =
        w.run(bodies, bodies.size() > 1 ? std::min(w.settings.maxSteps, w.settings.crowdedSteps) : w.settings.maxSteps,
              giveUpBelow, cancel, lost, &result.lost, nullptr, refusedNow);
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
  w.stats.bodySteps += w.awakeSteps;
  w.stats.woken += static_cast<std::int64_t>(woken.size());
  w.stats.context += static_cast<std::int64_t>(lent.size() + 1 - bodies.size());
  w.stats.unrested += rested ? 0 : 1;
  w.readFinalContacts(bodies[0], candidate, result);
  result.penetration = w.deepest;
  result.woken = woken;
  for (std::size_t k = 0; k < woken.size(); ++k) {
    const auto& item = w.items[static_cast<std::size_t>(woken[k])];
    const Pose after = boxPose(bodies[k + 1], item);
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
  w.items.push_back(makeItem(spawn, settled.pose, w.settings.shape));
  w.items.back().geom = makeGeom(w.items.back(), nullptr);
  const int id = static_cast<int>(w.items.size() - 1);
  w.index(id);
  return id;
}

void PhysicsWorld::placedSurfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                                       std::vector<double>& heights, std::vector<char>& carries,
                                       std::vector<int>* found) const {
  impl_->surfacesBelow(points, top, bottom, heights, carries, found);
}

double PhysicsWorld::highestItemUnder(const OrientedBox& box, double ceiling, bool* carries) {
  return impl_->highestUnder(box, ceiling, carries);
}

bool PhysicsWorld::pressedFromAbove(const Body& body, const Pose& pose, double gap) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  const Pose raised{pose.position + Vec3{0, 0, gap}, pose.rotation};
  const Impl::Item probe = makeItem(body, raised, CollisionShape::ConvexHull);
  const dGeomID g = makeGeom(probe, nullptr);
  dReal reach[6];
  dGeomGetAABB(g, reach);
  bool pressed = false;
  for (int i = 0; i < dSpaceGetNumGeoms(w.furnitureSpace) && !pressed; ++i) {
    const dGeomID f = dSpaceGetGeom(w.furnitureSpace, i);
    dReal b[6];
    dGeomGetAABB(f, b);
    if (b[0] > reach[1] || reach[0] > b[1] || b[2] > reach[3] || reach[2] > b[3] || b[4] > reach[5] || reach[4] > b[5])
      continue;
    const int n = dCollide(g, f, static_cast<int>(w.scratch.size()), &w.scratch[0].geom, sizeof(dContact));
    // The normal points into the probe (ODE's order): down, where what presses it lies above.
    for (int k = 0; k < n && !pressed; ++k) {
      const dContactGeom& c = w.scratch[static_cast<std::size_t>(k)].geom;
      pressed = c.depth > 0 && c.normal[2] < -kPressedSlope;
    }
  }
  dGeomDestroy(g);
  return pressed;
}

double PhysicsWorld::contactDepth(int id, const Vec3& offset) {
  Impl& w = *impl_;
  const OdeCall call(w.ode);
  Impl::Item shifted = w.items.at(static_cast<std::size_t>(id));
  shifted.box.centre = shifted.box.centre + offset;
  dGeomID probe = makeGeom(shifted, nullptr);
  double deepest = -1;
  auto touch = [&](dGeomID other) {
    const int n = dCollide(probe, other, static_cast<int>(w.scratch.size()), &w.scratch[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i)
      deepest = std::max(deepest, static_cast<double>(w.scratch[static_cast<std::size_t>(i)].geom.depth));
  };
  for (int i = 0; i < dSpaceGetNumGeoms(w.furnitureSpace); ++i) touch(dSpaceGetGeom(w.furnitureSpace, i));
  for (int other : w.near(expanded(boxBounds(shifted.box), 0.01))) {
    if (other == id) continue;
    const Impl::Item& o = w.items[static_cast<std::size_t>(other)];
    setGeomPose(o.geom, geomPose(o));
    touch(o.geom);
  }
  dGeomDestroy(probe);
  return deepest;
}

const PhysicsStats& PhysicsWorld::stats() const { return impl_->stats; }
std::size_t PhysicsWorld::itemCount() const { return impl_->items.size(); }
Pose PhysicsWorld::itemPose(int id) const { return poseOf(impl_->items.at(static_cast<std::size_t>(id)).box); }
const OrientedBox& PhysicsWorld::itemBox(int id) const { return impl_->items.at(static_cast<std::size_t>(id)).box; }
bool PhysicsWorld::itemCarries(int id) const { return impl_->items.at(static_cast<std::size_t>(id)).carries; }

std::vector<int> PhysicsWorld::finalSettle(double seconds, double tolerance, Context* context) {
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
    bodies.push_back(makeBody(w.world, w.settings, lent.back(), item));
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
    w.run(bodies, steps, -INFINITY, context, {}, nullptr, context);
  } catch (const Cancelled&) {
    dJointGroupEmpty(w.contacts);
    Impl::release(lent, nullptr, bodies);  // the placed items keep their poses from before the settle
    throw;
  }
  std::vector<int> moved;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int id = ids[k];
    const Pose after = boxPose(bodies[k], w.items[static_cast<std::size_t>(id)]);
    if (length(after.position - w.items[static_cast<std::size_t>(id)].box.centre) > tolerance) moved.push_back(id);
    w.move(id, after);
  }
  Impl::release(lent, nullptr, bodies);
  setProgress(context, 1.0);
  return moved;
}

}  // namespace clutter
