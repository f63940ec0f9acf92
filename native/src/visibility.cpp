#include "visibility.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "clutter/errors.h"

namespace clutter {

std::vector<Vec3> hemisphereSpiral(int count) {
  std::vector<Vec3> points;
  if (count <= 0) return points;
  points.reserve(static_cast<std::size_t>(count));
  const double sphereCount = 2.0 * count;
  double azimuth = 0;
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (k + 0.5) / count;  // band centres: equal areas on the hemisphere
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    if (k > 0) azimuth += 3.6 / std::sqrt(sphereCount) / r;
    points.push_back({r * std::cos(azimuth), r * std::sin(azimuth), z});
  }
  return points;
}

namespace {

void embreeError(void* message, RTCError code, const char* text) {
  auto* out = static_cast<std::string*>(message);
  if (out->empty()) *out = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (text ? text : "");
}

}  // namespace

struct RayScene::Impl {
  std::string lastError;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Bounds bounds;

  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code != RTC_ERROR_NONE || !lastError.empty()) {
      std::string message = std::string(what) + " failed: " +
                            (lastError.empty() ? "Embree error " + std::to_string(static_cast<int>(code)) : lastError);
      lastError.clear();
      throw Error(message);
    }
  }
};

RayScene::RayScene() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");  // callers parallelise over regions themselves
  if (!impl_->device) throw Error("Embree could not create a device");
  rtcSetDeviceErrorFunction(impl_->device, embreeError, &impl_->lastError);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_MEDIUM);
  impl_->check("creating the Embree scene");
}

RayScene::~RayScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

void RayScene::addMesh(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
                       const Context* context) {
  if (triangles.empty()) return;
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), vertices.size()));
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), triangles.size()));
  if (!v || !t) {
    rtcReleaseGeometry(geometry);
    impl_->check("allocating Embree buffers");
    throw Error("allocating Embree buffers failed");
  }
  CancelPoll poll(context);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    poll();
    v[3 * i] = static_cast<float>(vertices[i].x);
    v[3 * i + 1] = static_cast<float>(vertices[i].y);
    v[3 * i + 2] = static_cast<float>(vertices[i].z);
    impl_->bounds.extend(vertices[i]);
  }
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    poll();
    for (int k = 0; k < 3; ++k) t[3 * i + k] = triangles[i][k];
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl_->scene, geometry);
  rtcReleaseGeometry(geometry);
  impl_->check("adding a mesh to the Embree scene");
}

void RayScene::commit(const Context* context) {
  if (context) {
    rtcSetSceneProgressMonitorFunction(
        impl_->scene, [](void* ctx, double) { return !static_cast<const Context*>(ctx)->cancelled(); },
        const_cast<Context*>(context));
  }
  rtcCommitScene(impl_->scene);
  rtcSetSceneProgressMonitorFunction(impl_->scene, nullptr, nullptr);
  if (context && context->cancelled()) {
    rtcGetDeviceError(impl_->device);  // clear RTC_ERROR_CANCELLED
    impl_->lastError.clear();
    throw Cancelled();
  }
  impl_->check("committing the Embree scene");
}

const Bounds& RayScene::bounds() const { return impl_->bounds; }

void* RayScene::embreeScene() const { return impl_->scene; }

double RayScene::firstHit(const Vec3& origin, const Vec3& direction, bool* leaving, double reach, Vec3* normal) const {
  RTCRayHit hit{};
  hit.ray.org_x = static_cast<float>(origin.x);
  hit.ray.org_y = static_cast<float>(origin.y);
  hit.ray.org_z = static_cast<float>(origin.z);
  hit.ray.dir_x = static_cast<float>(direction.x);
  hit.ray.dir_y = static_cast<float>(direction.y);
  hit.ray.dir_z = static_cast<float>(direction.z);
  hit.ray.tnear = 0.0f;
  // Rounded up, so that every hit this returns within `reach` is found: the nearest in range is
  // the nearest of all, found as it was without a reach (its distance does not depend on tfar).
  hit.ray.tfar = std::nextafter(static_cast<float>(reach / length(direction) * (1 + 1e-6)),
                                std::numeric_limits<float>::infinity());
  hit.ray.mask = 0xFFFFFFFFu;
  hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(impl_->scene, &context, &hit);
  if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::numeric_limits<double>::infinity();
  // Embree's geometric normal of a counter-clockwise triangle is its outward normal.
  if (leaving) *leaving = hit.hit.Ng_x * direction.x + hit.hit.Ng_y * direction.y + hit.hit.Ng_z * direction.z > 0;
  if (normal) *normal = normalized(Vec3{hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z});
  return hit.ray.tfar * length(direction);
}

Sight regionSight(const RayScene& scene, const RegionSampler& sampler, const Vec3& normal, const VisibilityQuery& query,
                  const std::vector<Vec3>& spiral, Random& random) {
  const std::size_t rays = static_cast<std::size_t>(std::clamp<int>(query.rays, 0, static_cast<int>(spiral.size())));
  if (rays == 0) return {};
  thread_local std::vector<RTCRay> stream;
  stream.resize(rays);
  const Vec3 lift = normal * query.surfaceOffset;
  for (std::size_t i = 0; i < rays; ++i) {
    const Vec3 from = query.centre + spiral[i] * query.radius;
    const Vec3 d = sampler.sample(random) + lift - from;
    RTCRay& r = stream[i];
    r.org_x = static_cast<float>(from.x);
    r.org_y = static_cast<float>(from.y);
    r.org_z = static_cast<float>(from.z);
    r.dir_x = static_cast<float>(d.x);
    r.dir_y = static_cast<float>(d.y);
    r.dir_z = static_cast<float>(d.z);
    r.tnear = 0.0f;
    r.tfar = 1.0f;
    r.time = 0.0f;
    r.mask = 0xFFFFFFFFu;
    r.id = static_cast<unsigned>(i);
    r.flags = 0;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(scene.impl_->scene, &context, stream.data(), static_cast<unsigned>(rays), sizeof(RTCRay));
  std::size_t visible = 0;
  Vec3 back{0, 0, 0};
  for (const RTCRay& r : stream) {
    if (!(r.tfar >= 0.0f)) continue;  // Embree sets tfar to -inf on an occluded ray
    ++visible;
    back = back - normalized(Vec3{r.dir_x, r.dir_y, r.dir_z});
  }
  return {static_cast<double>(visible) / static_cast<double>(rays),
          visible ? back * (1.0 / static_cast<double>(visible)) : back};
}

double regionClearance(const RayScene& scene, const RegionSampler& sampler, int rays, double surfaceOffset,
                       Random& random) {
  double most = rays > 0 ? 0 : std::numeric_limits<double>::infinity();
  for (int i = 0; i < rays; ++i) {
    const Vec3 origin = sampler.sample(random) + kWorldUp * surfaceOffset;
    most = std::max(most, scene.firstHit(origin, kWorldUp) + surfaceOffset);
  }
  return most;
}

}  // namespace clutter
