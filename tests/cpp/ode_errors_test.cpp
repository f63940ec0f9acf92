// ODE gets only what it can take, and an error it raises leaves no state behind: later worlds
// are destroyed as usual, so a long session's memory stays flat.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <string>

#include "clutter/errors.h"
#include "physics.h"
#include "scenes.h"

namespace clutter {
namespace {

Body flatBox(Vec3 centre, Vec3 half) {
  Body b;
  b.box = {centre, Quat{}, half};
  return b;
}

// Resident memory of this process, in MB.
double residentMB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// How much resident memory 100 calls of `call` add, in MB, after a warm-up of the allocator.
template <class Call>
double growthOver100(const char* what, Call&& call) {
  for (int i = 0; i < 5; ++i) call();
  const double before = residentMB();
  for (int i = 0; i < 100; ++i) call();
  const double after = residentMB();
  std::printf("resident memory over 100 %s: %.1f MB -> %.1f MB\n", what, before, after);
  return after - before;
}

// A large furniture mesh, so that a leaked world shows: its trimesh and tree are megabytes.
std::vector<SceneObject> largeFurniture() {
  std::vector<SceneObject> furniture = test::deskScene();
  furniture.push_back({"floor", test::grid(80, 3.0, 0.0, false), 1.0});
  return furniture;
}

TEST(OdeInput, LooseVerticesAndPartialTrianglesMakeAWorkingTrimesh) {
  // More vertices than three times the triangles: ODE asserts numVertices <= numEdges unless the
  // trimesh holds only the vertices its triangles use.
  std::vector<SceneObject> desk = test::deskScene();
  PolygonMesh& mesh = desk[0].mesh;
  for (int i = 0; i < 500; ++i) mesh.vertices.push_back({5.0 + i, 5.0, 5.0});
  // Triangles for the top face only (face 1 of the first box: corners 4 5 7 6).
  mesh.triangles = {{4, 5, 7}, {4, 7, 6}};
  ASSERT_GT(mesh.vertices.size(), 3 * mesh.triangles.size());
  PhysicsWorld world(desk, PhysicsSettings{});
  const SettleResult r = world.settle(flatBox({0.6, 0.3, 0.75 + 0.015 + 0.001}, {0.075, 0.11, 0.015}));
  EXPECT_TRUE(r.rested);
  EXPECT_NEAR(r.pose.position.z, 0.765, 0.001);
}

TEST(OdeInput, MemoryStaysFlatAfterAnOdeError) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer quarantines freed memory, so resident memory grows regardless; under it
  // LeakSanitizer checks for leaks instead (scripts/test.sh --sanitize).
  GTEST_SKIP() << "resident memory is not measurable under AddressSanitizer";
#endif
  const std::vector<SceneObject> furniture = largeFurniture();
  // A body with no size has no mass: ODE's dBodySetMass raises, which the world reports.
  {
    PhysicsWorld broken(furniture, PhysicsSettings{});
    try {
      broken.settle(flatBox({0.6, 0.3, 0.8}, {0, 0, 0}));
      ADD_FAILURE() << "a massless body should make ODE raise";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("ODE error"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(growthOver100("worlds after an ODE error",
                          [&] {
                            PhysicsWorld world(furniture, PhysicsSettings{});
                            EXPECT_TRUE(world.settle(flatBox({0.6, 0.3, 0.766}, {0.075, 0.11, 0.015})).rested);
                          }),
            5.0);
}

TEST(OdeInput, AnErrorWhileSpacesCollideLeaksNoFurniture) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "resident memory is not measurable under AddressSanitizer";
#endif
  // An item 1e9 m out is past the integer cells of ODE's hash space: it asserts mid-collide, which
  // leaves that space locked. What that space holds may be leaked, with the world (some 20 kB); the
  // furniture's trimeshes (600 kB here), the other spaces and the world's step memory may not.
  const std::vector<SceneObject> furniture = largeFurniture();
  EXPECT_LT(growthOver100("worlds broken mid-collide",
                          [&] {
                            PhysicsWorld world(furniture, PhysicsSettings{});
                            const Body near = flatBox({0.6, 0.3, 0.766}, {0.075, 0.11, 0.015});
                            world.commit(near, world.settle(near));
                            const Body far = flatBox({1e9, 0.3, 0.766}, {0.075, 0.11, 0.015});
                            SettleResult where;
                            where.pose = {far.box.centre, far.box.rotation};
                            world.commit(far, where);
                            try {
                              world.finalSettle(0.1, 0.01);
                              ADD_FAILURE() << "an item 1e9 m out should make ODE raise";
                            } catch (const Error& e) {
                              EXPECT_NE(std::string(e.what()).find("aabbBound"), std::string::npos) << e.what();
                            }
                          }),
            3.0);
}

}  // namespace
}  // namespace clutter
