// ODE gets only what it can take, and an error it raises leaves no state behind: later worlds
// are destroyed as usual, so a long session's memory stays flat.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <string>

#include "clutter/errors.h"
#include "clutter/physics.h"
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
  // A large furniture mesh, so that a leaked world shows: its trimesh and tree are megabytes.
  std::vector<SceneObject> furniture = test::deskScene();
  furniture.push_back({"floor", test::grid(80, 3.0, 0.0, false), 1.0});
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
  auto oneCall = [&] {
    PhysicsWorld world(furniture, PhysicsSettings{});
    const SettleResult r = world.settle(flatBox({0.6, 0.3, 0.766}, {0.075, 0.11, 0.015}));
    EXPECT_TRUE(r.rested);
  };
  for (int i = 0; i < 5; ++i) oneCall();  // allocator warm-up
  const double before = residentMB();
  for (int i = 0; i < 100; ++i) oneCall();
  const double after = residentMB();
  std::printf("resident memory over 100 worlds after an ODE error: %.1f MB -> %.1f MB\n", before, after);
  EXPECT_LT(after - before, 5.0);
}

}  // namespace
}  // namespace clutter
