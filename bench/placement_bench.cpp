// Benchmarks of physics and placement against the targets:
//   build/bench/clutter_placement_bench
// It prints the cost of one candidate settle against a raw ODE settle of one box on the same
// furniture, the milliseconds per placed item as clutter accumulates (10, 100 and 1,000 items
// placed), and box against convex-hull collision shapes.
#include <ode/ode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "job.h"
#include "physics.h"
#include "scenes.h"

namespace clutter {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// A grid of desks, so that 1,000 items have room.
std::vector<SceneObject> desks(int rows, int columns) {
  std::vector<SceneObject> out;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      SceneObject o = test::deskScene()[0];
      o.name = "desk" + std::to_string(r * columns + c);
      for (Vec3& v : o.mesh.vertices) v = v + Vec3{c * 2.0, r * 1.5, 0};
      out.push_back(std::move(o));
    }
  return out;
}

// ODE alone: one box dropped onto the desk trimesh, with the same stepper, contacts and rest test
// as our settles, and nothing else.
double rawSettleMs(const std::vector<SceneObject>& desk, const PhysicsSettings& p, int repeats) {
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.81);
  dWorldSetERP(world, 0.4);
  dWorldSetCFM(world, 1e-6);
  dWorldSetContactSurfaceLayer(world, 0.0002);
  dWorldSetContactMaxCorrectingVel(world, 0.2);
  dWorldSetQuickStepNumIterations(world, p.solverIterations);
  dRandSetSeed(1);
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  const auto tris = triangulate(desk[0].mesh);
  std::vector<double> v;
  for (const Vec3& x : desk[0].mesh.vertices) v.insert(v.end(), {x.x, x.y, x.z});
  std::vector<dTriIndex> idx;
  for (const Triangle& t : tris) idx.insert(idx.end(), {t[0], t[1], t[2]});
  dTriMeshDataID data = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(data, v.data(), 3 * sizeof(double), static_cast<int>(v.size() / 3), idx.data(),
                              static_cast<int>(idx.size()), 3 * sizeof(dTriIndex));
  dGeomID mesh = dCreateTriMesh(space, data, nullptr, nullptr, nullptr);
  dJointGroupID group = dJointGroupCreate(0);
  std::vector<double> times;
  for (int k = 0; k < repeats; ++k) {
    const auto t = Clock::now();
    dBodyID body = dBodyCreate(world);
    dGeomID box = dCreateBox(nullptr, 0.15, 0.22, 0.03);
    dMass m;
    dMassSetBox(&m, p.density, 0.15, 0.22, 0.03);
    dBodySetMass(body, &m);
    dGeomSetBody(box, body);
    dBodySetPosition(body, 0.2 + 0.8 * k / repeats, 0.3, 0.75 + 0.015 + 0.001);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, 0.1 * k);
    dBodySetRotation(body, R);
    // The same rest test as ours: drift over restSteps steps within the rest speeds' reach.
    const double window = p.restSteps * p.timeStep;
    dVector3 anchor{0, 0, 0};
    dQuaternion anchorTurn{1, 0, 0, 0};
    int calm = 0;
    for (int step = 0; step < p.maxSteps && calm <= p.restSteps; ++step) {
      dContact c[16];
      const int n = dCollide(box, mesh, 16, &c[0].geom, sizeof(dContact));
      for (int i = 0; i < n; ++i) {
        c[i].surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactRolling;
        c[i].surface.mu = p.friction;
        c[i].surface.rho = p.rollingFriction;
        c[i].surface.soft_erp = 0.4;
        c[i].surface.soft_cfm = 1e-6;
        dJointAttach(dJointCreateContact(world, group, &c[i]), body, nullptr);
      }
      dWorldQuickStep(world, p.timeStep);
      dJointGroupEmpty(group);
      const dReal* x = dBodyGetPosition(body);
      const dReal* q = dBodyGetQuaternion(body);
      const double dot =
          std::fabs(q[0] * anchorTurn[0] + q[1] * anchorTurn[1] + q[2] * anchorTurn[2] + q[3] * anchorTurn[3]);
      const bool still = calm > 0 &&
                         std::hypot(x[0] - anchor[0], x[1] - anchor[1], x[2] - anchor[2]) <= p.restLinear * window &&
                         2 * std::acos(std::min(1.0, dot)) <= p.restAngular * window;
      if (!still) {
        std::copy(x, x + 3, anchor);
        std::copy(q, q + 4, anchorTurn);
        calm = 0;
      }
      ++calm;
    }
    dGeomDestroy(box);
    dBodyDestroy(body);
    times.push_back(msSince(t));
  }
  dJointGroupDestroy(group);
  dSpaceDestroy(space);
  dGeomTriMeshDataDestroy(data);
  dWorldDestroy(world);
  return median(times);
}

// Six placed items frozen along the desk at `row` (y): beside the candidates' path (static context
// in every settle) or at the far edge (in the world, but no part of a settle).
double candidateSettleMs(const std::vector<SceneObject>& desk, const PhysicsSettings& p, int repeats, double row) {
  PhysicsWorld world(desk, p);
  for (int i = 0; i < 6; ++i) {
    Body b;
    b.box = {{0.1 + 0.18 * i, row, 0.75 + 0.015}, {}, {0.075, 0.05, 0.015}};
    SettleResult at;
    at.pose = {b.box.centre, b.box.rotation};
    world.commit(b, at);
  }
  std::vector<double> times;
  for (int k = 0; k < repeats; ++k) {
    Body b;
    b.box = {{0.2 + 0.8 * k / repeats, 0.3, 0.75 + 0.015 + 0.001},
             Quat::fromAxisAngle(kWorldUp, 0.1 * k),
             {0.075, 0.11, 0.015}};
    const auto t = Clock::now();
    const SettleResult r = world.settle(b);
    times.push_back(msSince(t));
    if (!r.rested) std::printf("  (a benchmark settle did not rest)\n");
  }
  return median(times);
}

struct Run {
  double perItemMs[3];  // median over items 1-10, 91-100, 991-1000 of the run
  double meanMs;        // over every item of the run
  double placementS;    // the whole placement phase
  std::size_t placed, rejected, unsettled;
  double finalSettleS;
  std::int64_t settled, evaluated;
};

Run placeMany(int count, CollisionShape shape) {
  const auto scene = desks(10, 10);
  const Library lib = test::deskLibrary(shape != CollisionShape::Box);
  JobSettings s;
  s.count = count;
  s.minimumBudget = {12, 12};
  s.maximumBudget = {12, 12};
  s.physics.shape = shape;
  TagSet tags;
  const JobResult r = placeClutter(scene, lib, tags, s);
  Run out{};
  const int windows[3][2] = {{0, 10}, {90, 100}, {990, 1000}};
  for (int w = 0; w < 3; ++w) {
    std::vector<double> ms;
    for (int i = windows[w][0]; i < windows[w][1] && i < static_cast<int>(r.itemSeconds.size()); ++i)
      ms.push_back(1000 * r.itemSeconds[static_cast<std::size_t>(i)]);
    out.perItemMs[w] = ms.empty() ? NAN : median(ms);
  }
  double total = 0;
  for (double t : r.itemSeconds) total += 1000 * t;
  out.meanMs = r.itemSeconds.empty() ? NAN : total / static_cast<double>(r.itemSeconds.size());
  out.placementS = r.timings.at("placement");
  out.settled = r.candidatesSettled;
  out.evaluated = r.candidatesEvaluated;
  out.placed = r.placed.size();
  out.rejected = r.rejected.size();
  out.unsettled = r.unsettled.size();
  out.finalSettleS = r.timings.at("final_settle");
  return out;
}

}  // namespace
}  // namespace clutter

int main(int argc, char** argv) {
  using namespace clutter;
  const bool settleOnly = argc > 1 && std::string(argv[1]) == "--settle-only";
  initPhysicsForThread();
  const auto desk = test::deskScene();
  const PhysicsSettings p;
  const double raw = rawSettleMs(desk, p, 60), alone = candidateSettleMs(desk, p, 60, 0.53),
               beside = candidateSettleMs(desk, p, 60, 0.08);
  std::printf("one settle of a book on the desk (median of 60):\n");
  std::printf("  raw ODE, one box: %.3f ms\n", raw);
  std::printf("  candidate settle, placed clutter elsewhere: %.3f ms   ratio %.2f  (target < 1.5: %s)\n", alone,
              alone / raw, alone / raw < 1.5 ? "met" : "MISSED");
  std::printf("  candidate settle, six placed items beside it as context: %.3f ms   ratio %.2f\n", beside,
              beside / raw);

  if (settleOnly) return 0;
  std::printf(
      "\nmilliseconds per placed item, 12 x 12 budget, 100 desks of about ten items each (median of each window of 10 "
      "items):\n");
  const Run box = placeMany(1000, CollisionShape::Box);
  std::printf("  box:  after 10: %6.2f   after 100: %6.2f   after 1000: %6.2f   (target 10 ms, flat: %s)\n",
              box.perItemMs[0], box.perItemMs[1], box.perItemMs[2],
              box.perItemMs[2] < 1.5 * box.perItemMs[0] ? "flat" : "GROWS");
  std::printf(
      "        mean over all 1000: %.2f ms; placement %.2f s (target 10 s), then the final settle of all: %.2f s\n",
      box.meanMs, box.placementS, box.finalSettleS);
  std::printf("        placed %zu, rejected %zu, unsettled %zu; settled %lld of %lld candidates\n", box.placed,
              box.rejected, box.unsettled, static_cast<long long>(box.settled), static_cast<long long>(box.evaluated));
  const Run hull = placeMany(100, CollisionShape::ConvexHull);
  const Run box100 = placeMany(100, CollisionShape::Box);
  std::printf("\nbox against convex hull (100 items with chamfered-box hulls):\n");
  std::printf("  box:  %.2f ms an item, unsettled %zu, rejected %zu\n", box100.perItemMs[1], box100.unsettled,
              box100.rejected);
  std::printf("  hull: %.2f ms an item, unsettled %zu, rejected %zu\n", hull.perItemMs[1], hull.unsettled,
              hull.rejected);
  return 0;
}
