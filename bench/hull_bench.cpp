// The hand-written 3D convex hull (native/src/hull.cpp) against Debian's qhull (libqhull_r) on
// the sizes Clutter hulls:
//   build/bench/clutter_hull_bench [models folder]   (default ../shared/assets/base_meshes/models)
// the box corners of a batch (positional conformity: a few dozen points, many thousand times
// per item), each real model's vertices and its hull's vertices (item shapes and colliders),
// and item-like point sets of 10,000 to 50,000 points. It prints the median microseconds of
// both per call (CPU time), their ratio, the vertex counts each finds and how far their volumes
// differ.
#include <libqhull_r/libqhull_r.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clutter/pose.h"
#include "clutter/random.h"
#include "hull.h"

namespace clutter {
namespace {

// ------------------------------------------------------------------ qhull, same output as ours

struct QhullResult {
  bool solid = false;
  ConvexHull hull;
  double volume = 0;
};

// Triangulated hull ("Qt"); vertices in input order, triangles turned outward by qhull's normal.
QhullResult qhullHull(const std::vector<Vec3>& points, bool wantHull) {
  QhullResult out;
  if (points.size() < 4) return out;
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  static FILE* quiet = std::fopen("/dev/null", "w");
  qhT qhStorage;
  qhT* qh = &qhStorage;
  qh_zero(qh, quiet);
  char options[] = "qhull Qt";
  const int exitcode =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options, nullptr, quiet);
  if (exitcode == 0) {
    out.solid = true;
    Vec3 c;
    for (const Vec3& p : points) c += p;
    c = c / static_cast<double>(points.size());
    std::vector<int> remap;
    if (wantHull) {
      remap.assign(points.size(), -1);
      vertexT* vertex;
      FORALLvertices remap[static_cast<std::size_t>(qh_pointid(qh, vertex->point))] = 0;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (remap[i] == 0) {
          remap[i] = static_cast<int>(out.hull.vertices.size());
          out.hull.vertices.push_back(points[i]);
        }
    }
    double sixfold = 0;
    facetT* facet;
    FORALLfacets {
      int id[3], k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) id[k++] = qh_pointid(qh, vertex->point);
      const Vec3 n{facet->normal[0], facet->normal[1], facet->normal[2]};
      const Vec3 &a = points[static_cast<std::size_t>(id[0])], &b = points[static_cast<std::size_t>(id[1])];
      const Vec3& d = points[static_cast<std::size_t>(id[2])];
      if (dot(cross(b - a, d - a), n) < 0) std::swap(id[1], id[2]);
      const Vec3 &p0 = points[static_cast<std::size_t>(id[0])], &p1 = points[static_cast<std::size_t>(id[1])];
      const Vec3& p2 = points[static_cast<std::size_t>(id[2])];
      sixfold += dot(p0 - c, cross(p1 - c, p2 - c));
      if (wantHull)
        out.hull.triangles.push_back({remap[static_cast<std::size_t>(id[0])], remap[static_cast<std::size_t>(id[1])],
                                      remap[static_cast<std::size_t>(id[2])]});
    }
    out.volume = std::max(0.0, sixfold / 6.0);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return out;
}

// ------------------------------------------------------------------ inputs

// Every mesh of a .glb, its POSITION accessors joined (node transforms left out: a hull's cost
// does not depend on them).
std::vector<std::vector<Vec3>> glbMeshes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 20 || u32(0) != 0x46546C67u) return {};  // "glTF"
  const std::uint32_t jsonLength = u32(12);
  const auto json = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + jsonLength);
  const std::size_t bin = 20 + jsonLength + 8;
  std::vector<std::vector<Vec3>> meshes;
  for (const auto& mesh : json["meshes"]) {
    std::vector<Vec3> points;
    for (const auto& primitive : mesh["primitives"]) {
      const auto& accessor = json["accessors"][primitive["attributes"]["POSITION"].get<std::size_t>()];
      const auto& view = json["bufferViews"][accessor["bufferView"].get<std::size_t>()];
      const std::size_t stride = view.value("byteStride", 12u);
      const std::size_t start = bin + view.value("byteOffset", 0u) + accessor.value("byteOffset", 0u);
      for (std::size_t i = 0; i < accessor["count"].get<std::size_t>(); ++i) {
        float xyz[3];
        std::memcpy(xyz, bytes.data() + start + i * stride, sizeof xyz);
        points.push_back({xyz[0], xyz[1], xyz[2]});
      }
    }
    meshes.push_back(std::move(points));
  }
  return meshes;
}

// A mug-like item: a cylinder's wall and base with a ring of a handle, n points on its surface.
std::vector<Vec3> mugPoints(std::size_t n, std::uint64_t seed) {
  Random r(seed);
  std::vector<Vec3> pts;
  while (pts.size() < n) {
    const double a = r.uniform(0, 2 * M_PI), pick = r.uniform();
    if (pick < 0.7) {
      pts.push_back({0.04 * std::cos(a), 0.04 * std::sin(a), r.uniform(0, 0.1)});
    } else if (pick < 0.85) {
      const double radius = 0.04 * std::sqrt(r.uniform());  // uniform over the base's disc
      pts.push_back({radius * std::cos(a), radius * std::sin(a), 0});
    } else {
      pts.push_back({0.055 + 0.02 * std::cos(a), 0.004 * r.uniform(-1, 1), 0.05 + 0.03 * std::sin(a)});
    }
  }
  return pts;
}

// Points on a sphere: every one is a hull vertex, the builders' hardest case.
std::vector<Vec3> spherePoints(std::size_t n) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * static_cast<double>(i) + 1) / static_cast<double>(n), rho = std::sqrt(1 - z * z);
    const double phi = static_cast<double>(i) * 2.399963229728653;
    pts.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
  }
  return pts;
}

// The corners of `boxes` books lying in a loose pile, as positional conformity passes them.
std::vector<Vec3> batchCorners(int boxes, std::uint64_t seed) {
  Random r(seed);
  std::vector<Vec3> pts;
  for (int b = 0; b < boxes; ++b) {
    const OrientedBox box{{r.uniform(-0.05, 0.05), r.uniform(-0.05, 0.05), 0.015 + 0.03 * b},
                          Quat::fromAxisAngle({0, 0, 1}, r.uniform(-0.3, 0.3)),
                          {0.075, 0.11, 0.015}};
    for (const Vec3& c : box.corners()) pts.push_back(c);
  }
  return pts;
}

// ------------------------------------------------------------------ timing

// This thread's CPU time: on a machine shared with other work, wall time measures the others too.
double cpuMicroseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

// Median over five runs of the CPU microseconds per call, each run repeating for at least 20 ms.
double microseconds(const std::function<void()>& call) {
  std::vector<double> runs;
  for (int run = 0; run < 5; ++run) {
    int calls = 0;
    const double start = cpuMicroseconds();
    double elapsed = 0;
    do {
      call();
      ++calls;
      elapsed = cpuMicroseconds() - start;
    } while (elapsed < 20000);
    runs.push_back(elapsed / calls);
  }
  std::sort(runs.begin(), runs.end());
  return runs[2];
}

struct Totals {
  double ours = 0, qhull = 0;
};

void row(const std::string& name, const std::vector<Vec3>& pts, bool hull, Totals& totals) {
  volatile double sink = 0;
  std::size_t oursVertices = 0, qhullVertices = 0;
  double oursVolume = 0, qhullVolume = 0;
  double us = 0, uq = 0;
  if (hull) {
    const ConvexHull h = convexHull(pts);
    oursVertices = h.vertices.size();
    oursVolume = convexHullVolume(h.vertices);
    const QhullResult q = qhullHull(pts, true);
    qhullVertices = q.hull.vertices.size();
    qhullVolume = q.volume;
    us = microseconds([&] { sink = sink + static_cast<double>(convexHull(pts).vertices.size()); });
    uq = microseconds([&] { sink = sink + static_cast<double>(qhullHull(pts, true).hull.vertices.size()); });
  } else {
    oursVolume = convexHullVolume(pts);
    qhullVolume = qhullHull(pts, false).volume;
    us = microseconds([&] { sink = sink + convexHullVolume(pts); });
    uq = microseconds([&] { sink = sink + qhullHull(pts, false).volume; });
  }
  totals.ours += us;
  totals.qhull += uq;
  const double relative = oursVolume > 0 ? std::fabs(qhullVolume - oursVolume) / oursVolume : 0;
  if (hull)
    std::printf("%-28s %7zu %10.1f %10.1f %7.2f %6zu %6zu %9.1e\n", name.c_str(), pts.size(), us, uq, uq / us,
                oursVertices, qhullVertices, relative);
  else
    std::printf("%-28s %7zu %10.1f %10.1f %7.2f %6s %6s %9.1e\n", name.c_str(), pts.size(), us, uq, uq / us, "-", "-",
                relative);
}

void header(const char* title) {
  std::printf("\n%s\n%-28s %7s %10s %10s %7s %6s %6s %9s\n", title, "case", "points", "ours us", "qhull us", "q/ours",
              "v ours", "v qh", "dvolume");
}

}  // namespace
}  // namespace clutter

int main(int argc, char** argv) {
  using namespace clutter;
  const std::filesystem::path models = argc > 1 ? argv[1] : "../shared/assets/base_meshes/models";

  Totals batch;
  header("positional conformity: convexHullVolume of a batch's box corners (per candidate)");
  for (int boxes : {2, 4, 8, 12}) row(std::to_string(boxes) + " books' corners", batchCorners(boxes, 7), false, batch);

  Totals real, realHulls;
  std::vector<std::pair<std::string, std::vector<Vec3>>> items;
  if (std::filesystem::is_directory(models)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(models))
      if (entry.path().extension() == ".glb") {
        const auto meshes = glbMeshes(entry.path());
        for (std::size_t m = 0; m < meshes.size(); ++m)
          if (meshes[m].size() >= 100)
            items.emplace_back(entry.path().stem().string() + (meshes.size() > 1 ? "#" + std::to_string(m) : ""),
                               meshes[m]);
      }
    std::sort(items.begin(), items.end(), [](const auto& a, const auto& b) {
      return a.second.size() != b.second.size() ? a.second.size() < b.second.size() : a.first < b.first;
    });
    header("real models: convexHull of each mesh's vertices (item shapes)");
    for (const auto& [name, pts] : items) row(name, pts, true, real);
    header("real models: convexHull of each mesh's hull vertices (what a collider is built from)");
    for (const auto& [name, pts] : items) {
      const std::vector<Vec3> hullPoints = convexHull(pts).vertices;
      row(name, hullPoints, true, realHulls);
    }
  } else {
    std::printf("\nreal models skipped: %s is not a folder\n", models.c_str());
  }

  Totals large;
  header("item-like point sets up to 50,000 points (convexHull)");
  for (std::size_t n : {10000u, 25000u, 50000u}) row("mug surface", mugPoints(n, 3), true, large);
  for (std::size_t n : {1000u, 10000u, 50000u}) row("sphere (all vertices)", spherePoints(n), true, large);

  std::printf("\nsums of the medians (us): ours / qhull\n");
  std::printf("  batch corners      %10.1f %10.1f  (qhull %.2fx)\n", batch.ours, batch.qhull, batch.qhull / batch.ours);
  if (!items.empty()) {
    std::printf("  real meshes        %10.1f %10.1f  (qhull %.2fx)\n", real.ours, real.qhull, real.qhull / real.ours);
    std::printf("  real hull vertices %10.1f %10.1f  (qhull %.2fx)\n", realHulls.ours, realHulls.qhull,
                realHulls.qhull / realHulls.ours);
  }
  std::printf("  large sets         %10.1f %10.1f  (qhull %.2fx)\n", large.ours, large.qhull, large.qhull / large.ours);
  return 0;
}
