// The shapes of placed items and candidates (box, cylinder, convex hull, and the furniture's
// trimeshes), their ODE geoms and bodies, and the hull's contact manifold.
#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>

#include "hull.h"
#include "physics_parts.h"

namespace clutter::detail {

namespace {

// The hull manifold (hullManifold): how far the direction tilts to pick a side's corner, how near
// the contact plane a corner must come, how far apart contacts are, and the probing ray's lead-in.
constexpr double kManifoldTilt = 0.1;
constexpr double kManifoldSlack = 0.00005;  // m: 0.5 mm propped a pen 6 degrees off its rest on a phantom corner
constexpr double kManifoldSpacing = 0.005;  // m
constexpr double kManifoldProbe = 0.01;     // m

HullCollider hullCollider(const std::vector<Vec3>& points) {
  HullCollider out;
  const ConvexHull hull = convexHull(points);
  std::vector<Vec3> normals;
  bool centreInside = true;
  for (const auto& t : hull.triangles) {
    const Vec3& a = hull.vertices[static_cast<std::size_t>(t[0])];
    normals.push_back(normalized(
        cross(hull.vertices[static_cast<std::size_t>(t[1])] - a, hull.vertices[static_cast<std::size_t>(t[2])] - a)));
    centreInside &= dot(normals.back(), a) > 0;
  }
  // ODE's convex geom wants its origin inside (it warns on stdout for each face otherwise, and
  // libccd starts from it): a hull that does not hold the box's centre gets its vertices' mean.
  if (!centreInside) {
    for (const Vec3& v : hull.vertices) out.geomOrigin = out.geomOrigin + v;
    out.geomOrigin = out.geomOrigin * (1.0 / static_cast<double>(hull.vertices.size()));
  }
  for (const Vec3& v : hull.vertices) {
    const Vec3 p = v - out.geomOrigin;
    out.points.insert(out.points.end(), {p.x, p.y, p.z});
  }
  for (std::size_t k = 0; k < hull.triangles.size(); ++k) {
    const auto& t = hull.triangles[k];
    const Vec3& n = normals[k];
    out.planes.insert(out.planes.end(),
                      {n.x, n.y, n.z, dot(n, hull.vertices[static_cast<std::size_t>(t[0])] - out.geomOrigin)});
    out.polygons.insert(out.polygons.end(),
                        {3u, static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]), static_cast<unsigned>(t[2])});
  }
  return out;
}

// An item's settles (five an item at density, and a slender one's two nudges) and its commit make
// the same hull, and making it cost more than the settles' own code (6% of the shop at 1,000).
// The library's few models come back again and again: each thread keeps the last kCachedHulls.
constexpr std::size_t kCachedHulls = 64;
thread_local std::size_t collidersMade = 0;

const HullCollider& hullColliderOf(const std::vector<Vec3>& points) {
  struct Made {
    std::vector<Vec3> points;
    HullCollider collider;
  };
  thread_local std::deque<Made> made;  // the latest first
  // Compared bit for bit, so that a -0 is not taken for a 0.
  for (const Made& m : made)
    if (m.points.size() == points.size() &&
        std::memcmp(m.points.data(), points.data(), points.size() * sizeof(Vec3)) == 0)
      return m.collider;
  HullCollider collider = hullCollider(points);  // before the cache changes: it may throw
  ++collidersMade;
  if (made.size() == kCachedHulls) made.pop_back();
  made.push_front({points, std::move(collider)});
  return made.front().collider;
}

}  // namespace

std::size_t hullCollidersMade() { return collidersMade; }

std::vector<std::array<double, 2>> footprintHull(const OrientedBox& box) {
  std::vector<std::array<double, 2>> p;
  for (const Vec3& c : box.corners()) p.push_back({c.x, c.y});
  return convexHull2D(std::move(p));
}

void poseItem(PlacedItem& item, const Pose& pose) {
  item.box.centre = pose.position;
  item.box.rotation = pose.rotation;
  item.bounds = boxBounds(item.box);
  for (int i = 0; i < 3; ++i) item.axes[static_cast<std::size_t>(i)] = item.box.axis(i);
  item.footprint = footprintHull(item.box);
  item.carries = item.carriesByFace[static_cast<std::size_t>(faceUp(pose.rotation.conjugate().rotate(kWorldUp)))];
}

PlacedItem makeItem(const Body& body, const Pose& at, CollisionShape shape) {
  PlacedItem item;
  item.box.halfExtents = body.box.halfExtents;
  item.carriesByFace = body.carries;
  poseItem(item, at);
  item.collider = body.collider;
  switch (shape) {
    case CollisionShape::Box:
      item.kind = ColliderKind::Box;
      break;
    case CollisionShape::ConvexHull:
      item.kind = ColliderKind::Hull;
      break;
    case CollisionShape::Auto:
      item.kind = body.collider.kind;
      break;
  }
  // Lying, a round item rests as its hull does (a can's rims, a jar's wider lid), which is
  // how Bullet will see it; standing, the cylinder gives its base several contacts.
  if (item.kind == ColliderKind::Cylinder &&
      std::fabs(at.rotation.rotate(unitAxis(item.collider.axis)).z) < std::sqrt(0.5))
    item.kind = ColliderKind::Hull;
  if (item.kind == ColliderKind::Hull && body.hull.size() < 4) item.kind = ColliderKind::Box;
  if (item.kind == ColliderKind::Hull) {
    item.hull = hullColliderOf(body.hull);
  }
  return item;
}

Quat cylinderTurn(const PlacedItem& item) {
  if (item.kind != ColliderKind::Cylinder || item.collider.axis == 2) return {};
  return item.collider.axis == 0 ? Quat::fromAxisAngle({0, 1, 0}, M_PI / 2) : Quat::fromAxisAngle({1, 0, 0}, -M_PI / 2);
}

Pose geomPose(const PlacedItem& item) {
  return {item.box.centre + item.box.rotation.rotate(item.hull.geomOrigin), item.box.rotation * cylinderTurn(item)};
}

dGeomID makeGeom(const PlacedItem& item, dSpaceID space) {
  dGeomID g;
  if (item.kind == ColliderKind::Hull) {
    g = dCreateConvex(space, item.hull.planes.data(), static_cast<unsigned>(item.hull.planes.size() / 4),
                      item.hull.points.data(), static_cast<unsigned>(item.hull.points.size() / 3),
                      item.hull.polygons.data());
  } else if (item.kind == ColliderKind::Cylinder) {
    g = dCreateCylinder(space, item.collider.radius, 2 * item.box.halfExtents[item.collider.axis]);
  } else {
    const Vec3& h = item.box.halfExtents;
    g = dCreateBox(space, 2 * h.x, 2 * h.y, 2 * h.z);
  }
  dGeomSetData(g, const_cast<PlacedItem*>(&item));
  setGeomPose(g, geomPose(item));
  return g;
}

dBodyID makeBody(dWorldID world, const PhysicsSettings& settings, dGeomID g, const PlacedItem& item) {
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
  const Vec3 back = item.hull.geomOrigin - item.collider.massCentre;
  dGeomSetOffsetPosition(g, back.x, back.y, back.z);
  return b;
}

Pose boxPose(dBodyID b, const PlacedItem& item) {
  const Pose p = bodyPose(b);
  return {p.position - p.rotation.rotate(item.collider.massCentre), p.rotation};
}

// libccd gives a hull one contact a pair (one a triangle against a trimesh), on which a resting
// hull rocks from corner to corner. The rest of the manifold comes from the hull's own corners:
// the vertices farthest along the contact direction tilted four ways across it, each kept when it
// reaches the deepest contact's plane and a short ray finds the other surface under it.
int hullManifold(dGeomID a, dGeomID b, int n, int limit, std::vector<dContact>& c) {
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
  const PlacedItem& item = *static_cast<const PlacedItem*>(dGeomGetData(hull));
  const dReal* p = dGeomGetPosition(hull);
  dQuaternion q;
  dGeomGetQuaternion(hull, q);
  const Vec3 position{p[0], p[1], p[2]};
  const Quat rotation = normalizedQuat({q[0], q[1], q[2], q[3]});
  // Called for every hull's contact pair at every step: the corners' room is kept per thread.
  thread_local std::vector<Vec3> corners;
  corners.clear();
  double reach = -INFINITY;
  for (std::size_t i = 0; i + 2 < item.hull.points.size(); i += 3) {
    corners.push_back(position +
                      rotation.rotate({item.hull.points[i], item.hull.points[i + 1], item.hull.points[i + 2]}));
    reach = std::max(reach, dot(corners.back(), into));
  }
  // Thin items too: a pencil's face is 5 mm wide, and corners 5 mm apart left it on a line.
  const Vec3& h = item.box.halfExtents;
  const double spacing = std::min(kManifoldSpacing, 0.4 * std::min({h.x, h.y, h.z}));
  const Vec3 t1 = normalized(cross(normal, std::fabs(normal.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}));
  const Vec3 t2 = cross(normal, t1);
  dGeomID ray = nullptr;  // made when a corner is probed
  for (const Vec3& tilt : {t1, t1 * -1.0, t2, t2 * -1.0}) {
    if (n >= limit) break;
    const Vec3 direction = normalized(into + tilt * kManifoldTilt);
    const Vec3* far = &corners.front();
    double farthest = dot(*far, direction);
    for (const Vec3& v : corners)
      if (const double d = dot(v, direction); d > farthest) far = &v, farthest = d;
    const double depth = base.depth - (reach - dot(*far, into));
    if (depth < -kManifoldSlack) continue;  // that side does not touch
    bool fresh = true;
    for (int i = 0; i < n && fresh; ++i)
      fresh = length(*far - Vec3{c[i].geom.pos[0], c[i].geom.pos[1], c[i].geom.pos[2]}) > spacing;
    if (!fresh) continue;
    const Vec3 start = *far - into * kManifoldProbe;
    if (!ray) ray = dCreateRay(nullptr, 1.0);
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
  if (ray) dGeomDestroy(ray);
  return n;
}

void addFurnitureMesh(const SceneObject& o, FurnitureMeshes& meshes, dSpaceID space) {
  const std::vector<Triangle> tris = o.mesh.triangles.empty() ? triangulate(o.mesh) : o.mesh.triangles;
  if (tris.empty()) return;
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
  // ODE builds no AABB tree for a one-triangle trimesh, yet its convex-trimesh test walks that tree
  // (a null one): split the triangle at a side's midpoint, which leaves the surface as it was.
  if (idx.size() == 3) {
    const dTriIndex a = idx[0], b = idx[1], c = idx[2], m = static_cast<dTriIndex>(v.size() / 3);
    for (int k = 0; k < 3; ++k) v.push_back(0.5 * (v[3 * a + k] + v[3 * b + k]));
    idx = {a, m, c, m, b, c};
  }
  const int vertexCount = static_cast<int>(v.size() / 3);
  meshes.vertices.push_back(std::move(v));
  meshes.indices.push_back(std::move(idx));
  dTriMeshDataID data = dGeomTriMeshDataCreate();
  meshes.data.push_back(data);
  dGeomTriMeshDataBuildDouble(data, meshes.vertices.back().data(), 3 * sizeof(double), vertexCount,
                              meshes.indices.back().data(), static_cast<int>(meshes.indices.back().size()),
                              3 * sizeof(dTriIndex));
  // Convex-trimesh collision (libccd) needs the face angles.
  dGeomTriMeshDataPreprocess2(data, 1u << dTRIDATAPREPROCESS_BUILD_FACE_ANGLES, nullptr);
  dCreateTriMesh(space, data, nullptr, nullptr, nullptr);
}

}  // namespace clutter::detail
