// Benchmarks of the region and visibility core against the targets, with Embree's raw
// occlusion throughput measured in the same run on the same rays:
//   build/bench/clutter_bench [--benchmark_repetitions=N]
// The summary at the end prints medians and the visibility/raw ratio.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "clutter/analysis.h"
#include "shapes.h"
#include "visibility.h"

namespace clutter {
namespace {

constexpr int kRaysPerRegion = 100;

// A box whose faces are each an n x n grid with their own vertices, as exported with seams.
void addSubdividedBox(PolygonMesh& m, Vec3 lo, Vec3 hi, int n) {
  const Vec3 size = hi - lo;
  // Each face: origin corner and two edge vectors, wound so the normal points outward.
  const Vec3 faces[6][3] = {
      {{lo.x, lo.y, lo.z}, {0, size.y, 0}, {size.x, 0, 0}}, {{lo.x, lo.y, hi.z}, {size.x, 0, 0}, {0, size.y, 0}},
      {{lo.x, lo.y, lo.z}, {size.x, 0, 0}, {0, 0, size.z}}, {{lo.x, hi.y, lo.z}, {0, 0, size.z}, {size.x, 0, 0}},
      {{lo.x, lo.y, lo.z}, {0, 0, size.z}, {0, size.y, 0}}, {{hi.x, lo.y, lo.z}, {0, size.y, 0}, {0, 0, size.z}}};
  for (const auto& f : faces) {
    const Index base = static_cast<Index>(m.vertices.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.push_back(f[0] + f[1] * (double(i) / n) + f[2] * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Index a = base + static_cast<Index>(j * (n + 1) + i);
        test::addPolygon(m, {a, a + 1, a + static_cast<Index>(n + 2), a + static_cast<Index>(n + 1)});
      }
  }
}

// 1,000 furniture-sized boxes of 972 triangles each on a 40 x 25 grid: 972,000 triangles, and
// 1,000 top regions.
const std::vector<SceneObject>& furnitureScene() {
  static const std::vector<SceneObject> scene = [] {
    std::vector<SceneObject> objects;
    for (int k = 0; k < 1000; ++k) {
      SceneObject o;
      o.name = "box" + std::to_string(k);
      const double x = (k % 40) * 1.5, y = (k / 40) * 1.5, h = 0.4 + 0.05 * (k % 9);
      addSubdividedBox(o.mesh, {x, y, 0}, {x + 1.0, y + 0.6, h}, 9);
      o.mesh.triangles = triangulate(o.mesh);
      objects.push_back(std::move(o));
    }
    return objects;
  }();
  return scene;
}

// One object of 1,000,000 triangles: a 707 x 707 grid with a bump every few quads, which cuts
// its flat area into many regions.
const std::vector<SceneObject>& bigObject() {
  static const std::vector<SceneObject> scene = [] {
    SceneObject o;
    o.name = "terrain";
    o.mesh = test::grid(707, 70.7, 0.0, false);
    for (std::size_t v = 0; v < o.mesh.vertices.size(); ++v)
      if (v % 37 == 0) o.mesh.vertices[v].z += 0.1;
    return std::vector<SceneObject>{std::move(o)};
  }();
  return scene;
}

std::size_t triangleCount(const std::vector<SceneObject>& objects) {
  std::size_t n = 0;
  for (const SceneObject& o : objects)
    n += o.mesh.triangles.empty() ? triangulate(o.mesh).size() : o.mesh.triangles.size();
  return n;
}

void BM_RegionFinding(benchmark::State& state, const std::vector<SceneObject>& (*make)(), int threads) {
  const auto& objects = make();
  std::size_t regions = 0;
  for (auto _ : state) {
    const auto found = findSceneRegions(objects, 10.0, 1e-6, threads);
    regions = 0;
    for (const auto& r : found) regions += r.size();
    benchmark::DoNotOptimize(regions);
  }
  state.counters["triangles"] = static_cast<double>(triangleCount(objects));
  state.counters["regions"] = static_cast<double>(regions);
}

// What both visibility benchmarks share: the Embree scene and each region's sampler.
struct VisibilityFixture {
  RayScene scene;
  std::vector<Region> regions;
  std::vector<RegionSampler> samplers;
  std::vector<Vec3> spiral = hemisphereSpiral(kRaysPerRegion);

  VisibilityFixture() {
    const auto& objects = furnitureScene();
    for (const SceneObject& o : objects) scene.addMesh(o.mesh.vertices, o.mesh.triangles);
    scene.commit();
    for (auto& list : findSceneRegions(objects, 10.0, 1e-6, 0))
      for (Region& r : list) regions.push_back(std::move(r));
    for (const Region& r : regions) samplers.emplace_back(objects[r.objectIndex].mesh, r);
  }
  VisibilityQuery query(const Region& r) const { return {r.centroid, 2.0, kRaysPerRegion, 1e-5}; }
};

VisibilityFixture& fixture() {
  static VisibilityFixture f;
  return f;
}

void BM_Visibility(benchmark::State& state) {
  VisibilityFixture& f = fixture();
  double sum = 0;
  for (auto _ : state) {
    Random random(1);
    for (std::size_t i = 0; i < f.regions.size(); ++i)
      sum +=
          regionSight(f.scene, f.samplers[i], f.regions[i].normal, f.query(f.regions[i]), f.spiral, random).visibility;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * f.regions.size() * kRaysPerRegion));
  state.counters["regions"] = static_cast<double>(f.regions.size());
}

// The sampling part of our overhead, alone.
void BM_RegionSampling(benchmark::State& state) {
  VisibilityFixture& f = fixture();
  Vec3 out[kRaysPerRegion];
  double sum = 0;
  for (auto _ : state) {
    Random random(1);
    for (std::size_t i = 0; i < f.regions.size(); ++i) {
      for (Vec3& p : out) p = f.samplers[i].sample(random);
      sum += out[7].x;
    }
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * f.regions.size() * kRaysPerRegion));
}

// Embree alone: the same kind of rays, made before timing, traced region by region in streams.
void BM_EmbreeRawOcclusion(benchmark::State& state) {
  VisibilityFixture& f = fixture();
  std::vector<RTCRay> pristine;
  Random random(1);
  for (std::size_t i = 0; i < f.regions.size(); ++i) {
    const VisibilityQuery q = f.query(f.regions[i]);
    for (int k = 0; k < kRaysPerRegion; ++k) {
      const Vec3 o = q.centre + f.spiral[static_cast<std::size_t>(k)] * q.radius;
      const Vec3 d = f.samplers[i].sample(random) + f.regions[i].normal * q.surfaceOffset - o;
      RTCRay r{};
      r.org_x = float(o.x), r.org_y = float(o.y), r.org_z = float(o.z);
      r.dir_x = float(d.x), r.dir_y = float(d.y), r.dir_z = float(d.z);
      r.tnear = 0, r.tfar = 1, r.mask = 0xFFFFFFFFu;
      pristine.push_back(r);
    }
  }
  std::vector<RTCRay> rays(pristine.size());
  auto scene = static_cast<RTCScene>(f.scene.embreeScene());
  std::size_t clear = 0;
  for (auto _ : state) {
    std::copy(pristine.begin(), pristine.end(), rays.begin());
    for (std::size_t i = 0; i < f.regions.size(); ++i) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcOccluded1M(scene, &context, &rays[i * kRaysPerRegion], kRaysPerRegion, sizeof(RTCRay));
    }
    for (const RTCRay& r : rays) clear += r.tfar >= 0;
  }
  benchmark::DoNotOptimize(clear);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rays.size()));
}

// Keeps the median of every repeated benchmark, for the summary.
class MedianCollector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, benchmark::BenchmarkReporter::Run> medians;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.aggregate_name == "median" || (r.run_type == Run::RT_Iteration && !medians.count(r.run_name.function_name)))
        medians[r.run_name.function_name] = r;
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace
}  // namespace clutter

int main(int argc, char** argv) {
  using namespace clutter;
  benchmark::RegisterBenchmark("RegionFinding/furniture_1000_objects/threads:2", BM_RegionFinding, furnitureScene, 2)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RegionFinding/furniture_1000_objects/threads:1", BM_RegionFinding, furnitureScene, 1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RegionFinding/one_object_1M", BM_RegionFinding, bigObject, 1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Visibility/1000_regions_x_100_rays", BM_Visibility)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("RegionSampling/1000_regions_x_100_points", BM_RegionSampling)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("EmbreeRawOcclusion/same_scene", BM_EmbreeRawOcclusion)->Unit(benchmark::kMillisecond);

  std::vector<char*> args(argv, argv + argc);
  std::string reps = "--benchmark_repetitions=5";
  bool hasReps = false;
  for (int i = 1; i < argc; ++i) hasReps |= std::string(argv[i]).rfind("--benchmark_repetitions", 0) == 0;
  if (!hasReps) args.push_back(reps.data());
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  MedianCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  auto has = [&](const std::string& name) { return reporter.medians.count(name) > 0; };
  auto ms = [&](const std::string& name) {
    const auto& r = reporter.medians.at(name);
    return r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMillisecond ? 1.0 : 1e-6);
  };
  auto rate = [&](const std::string& name) { return reporter.medians.at(name).counters.at("items_per_second").value; };
  auto verdict = [](bool met) { return met ? "met" : "MISSED"; };
  std::printf("\nSummary (medians of the repetitions):\n");
  const std::string scene2 = "RegionFinding/furniture_1000_objects/threads:2",
                    scene1 = "RegionFinding/furniture_1000_objects/threads:1", big = "RegionFinding/one_object_1M",
                    ours = "Visibility/1000_regions_x_100_rays", raw = "EmbreeRawOcclusion/same_scene";
  if (has(scene2))
    std::printf("  region finding, 972k triangles in 1000 objects, 2 threads: %8.1f ms  (target < 1000 ms: %s)\n",
                ms(scene2), verdict(ms(scene2) < 1000));
  if (has(scene1)) std::printf("  region finding, same scene, 1 thread:                      %8.1f ms\n", ms(scene1));
  if (has(big))
    std::printf("  region finding, one object of 1M triangles, 1 thread:      %8.1f ms  (target < 1000 ms: %s)\n",
                ms(big), verdict(ms(big) < 1000));
  if (has(ours)) std::printf("  visibility, 1000 regions x 100 rays, 1 thread: %8.2f M rays/s\n", rate(ours) / 1e6);
  if (has(raw)) std::printf("  Embree raw occlusion, same rays and scene:      %8.2f M rays/s\n", rate(raw) / 1e6);
  if (has(ours) && has(raw))
    std::printf("  ratio visibility / raw: %.2f  (target >= 0.50: %s)\n", rate(ours) / rate(raw),
                verdict(rate(ours) / rate(raw) >= 0.5));
  return 0;
}
