#include "clutter/patterns.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <utility>

#include "clutter/errors.h"
#include "hull.h"

namespace clutter {

namespace {

constexpr int kFootprintGrid = 8;  // samples per side of each footprint tile; even, so a half-over box scores 0.5
constexpr double kTiny = 1e-12;

double clamp01(double v) { return v > 0 ? (v < 1 ? v : 1.0) : 0.0; }

// (x + iy)^4 of an axis's horizontal projection, summed over the box's axes: its argument is four
// times the yaw of the box's horizontal sides (so a quarter turn changes nothing), and its length
// fades smoothly as the sides tilt out of the horizontal.
std::complex<double> quarterTurnYaw(const Quat& rotation) {
  std::complex<double> sum = 0;
  for (const Vec3& local : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
    const Vec3 a = rotation.rotate(local);
    const std::complex<double> p(a.x, a.y);
    sum += (p * p) * (p * p);
  }
  return sum;
}

// A box's heading modulo a half turn (a rectangle's symmetry, not a square's), as a phase in
// 2-theta space: each local axis's horizontal part squared, weighted by a different cube root
// of unity so that no two perpendicular axes cancel. Equal for equal headings of equal faces.
std::complex<double> halfTurnYaw(const Quat& rotation) {
  static const std::complex<double> weights[3] = {1.0, std::polar(1.0, 2 * M_PI / 3), std::polar(1.0, 4 * M_PI / 3)};
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::complex<double> sum = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = rotation.rotate(axes[i]);
    const std::complex<double> p(a.x, a.y);
    sum += weights[i] * p * p;
  }
  return sum;
}

// Score from two phases: 1 when equal, 0 when opposite.
double phaseAgreement(std::complex<double> a, std::complex<double> b) {
  if (std::abs(a) < kTiny || std::abs(b) < kTiny) return 0.5;  // no defined yaw: neither agrees nor disagrees
  return clamp01(0.5 * (1.0 + std::cos(std::arg(a) - std::arg(b))));
}

}  // namespace

double weightedFitness(const PatternScores& s, const PatternWeights& w) {
  const double weights[] = {w.containment,       w.positional, w.defaultOrientation, w.orientationConformity,
                            w.boundaryAlignment, w.disruption, w.attractor,          w.facing};
  const double scores[] = {s.containment,       s.positional, s.defaultOrientation, s.orientationConformity,
                           s.boundaryAlignment, s.disruption, s.attractor,          s.facing};
  double sum = 0, total = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0)
      throw InvalidInput("pattern weight " + std::to_string(i) + " is " + std::to_string(weights[i]) +
                         "; pattern weights must be finite and >= 0");
    sum += weights[i] * scores[i];
    total += weights[i];
  }
  return total > 0 ? sum / total : 1.0;
}

namespace patterns {

// Area-weighted fraction of fixed grid samples inside the region. The footprint of a box is the
// zonogon spanned by its three projected edges, tiled exactly by three parallelograms (one per
// pair of edges), each sampled on a kFootprintGrid^2 grid of cell centres.
double containment(const OrientedBox& box, const RegionShape& region) {
  std::array<std::array<double, 2>, 3> e{};
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = box.axis(i) * (2.0 * box.halfExtents[i]);
    // Turn each edge into the upper half plane so that sorting by angle is a plain atan2.
    const bool flip = a.y < 0 || (a.y == 0 && a.x < 0);
    e[static_cast<std::size_t>(i)] = flip ? std::array<double, 2>{-a.x, -a.y} : std::array<double, 2>{a.x, a.y};
  }
  std::sort(e.begin(), e.end(),
            [](const auto& p, const auto& q) { return std::atan2(p[1], p[0]) < std::atan2(q[1], q[0]); });
  const double ox = box.centre.x - 0.5 * (e[0][0] + e[1][0] + e[2][0]);
  const double oy = box.centre.y - 0.5 * (e[0][1] + e[1][1] + e[2][1]);
  // Tiles (edge pair, offset in edges): with the edges in angular order a, b, c these are
  // P(a,b) and P(b,c) at the origin corner and P(a,c) shifted by b.
  struct Tile {
    int u, v;
    bool shifted;
  };
  const Tile tiles[] = {{0, 1, false}, {1, 2, false}, {0, 2, true}};
  double inside = 0, total = 0;
  for (const Tile& t : tiles) {
    const auto &u = e[static_cast<std::size_t>(t.u)], &v = e[static_cast<std::size_t>(t.v)];
    const double area = std::fabs(u[0] * v[1] - u[1] * v[0]);
    if (!(area > 0)) continue;
    const double bx = ox + (t.shifted ? e[1][0] : 0.0), by = oy + (t.shifted ? e[1][1] : 0.0);
    int hits = 0;
    for (int i = 0; i < kFootprintGrid; ++i)
      for (int j = 0; j < kFootprintGrid; ++j) {
        const double s = (i + 0.5) / kFootprintGrid, r = (j + 0.5) / kFootprintGrid;
        hits += region.contains(bx + s * u[0] + r * v[0], by + s * u[1] + r * v[1]);
      }
    inside += area * hits / (kFootprintGrid * kFootprintGrid);
    total += area;
  }
  if (!(total > 0)) return region.contains(box.centre.x, box.centre.y) ? 1.0 : 0.0;  // a box with no footprint
  return clamp01(inside / total);
}

// Summed box volumes over the volume of the convex hull of every corner, clamped to [0, 1].
BatchHull batchHull(const std::vector<OrientedBox>& batch) {
  BatchHull out;
  out.boxes = batch.size();
  for (const OrientedBox& b : batch) {
    out.volume += b.volume();
    for (const Vec3& c : b.corners()) out.vertices.push_back(c);
  }
  if (convexHullVolume(out.vertices) > 0) out.vertices = convexHull(out.vertices).vertices;
  if (out.vertices.empty()) return out;
  // The candidates scored against a batch lie on its region, seldom more than a shelf's length
  // away; one farther is hulled anew (GrowingHull).
  constexpr double kReach = 2.0;
  Bounds domain;
  for (const Vec3& v : out.vertices) domain.extend(v);
  const Vec3 e = domain.max - domain.min;
  const double reach = kReach + std::fmax(e.x, std::fmax(e.y, e.z));
  domain.min = domain.min - Vec3{reach, reach, reach};
  domain.max = domain.max + Vec3{reach, reach, reach};
  out.grown = std::make_shared<const GrowingHull>(out.vertices, domain);
  return out;
}

double positionalConformity(const OrientedBox& box, const BatchHull& batch) {
  if (batch.boxes == 0) return 1.0;
  const std::array<Vec3, 8> own = box.corners();
  std::vector<Vec3> corners(own.begin(), own.end());
  if (!batch.grown) corners.insert(corners.begin(), batch.vertices.begin(), batch.vertices.end());
  const double hull = batch.grown ? batch.grown->volumeWith(corners) : convexHullVolume(corners);
  if (!(hull > 0)) return 1.0;  // flat boxes all in one plane: nothing is spread out
  return clamp01((batch.volume + box.volume()) / hull);
}

double positionalConformity(const OrientedBox& box, const std::vector<OrientedBox>& batch) {
  return positionalConformity(box, batchHull(batch));
}

// (1 + cos of the angle between the item's local +Z and world up) / 2.
double defaultOrientation(const Quat& rotation) { return clamp01(0.5 * (1.0 + rotation.rotate(kWorldUp).z)); }

BatchOrientation batchOrientation(const std::vector<Quat>& batch) {
  BatchOrientation out;
  out.items = batch.size();
  for (const Quat& q : batch) {
    out.meanUp += q.conjugate().rotate(kWorldUp);
    const std::complex<double> y = halfTurnYaw(q);
    if (std::abs(y) > kTiny) out.meanYaw += y / std::abs(y);
  }
  return out;
}

// Product of two agreements with the batch: world up seen in the item's frame (which face is up,
// independent of yaw) against the batch's mean, as (1 + cos)/2; and the heading modulo a half
// turn against the batch's circular mean (see halfTurnYaw), 0 at a quarter turn.
double orientationConformity(const Quat& rotation, const BatchOrientation& batch) {
  if (batch.items == 0) return 1.0;
  const Vec3 up = rotation.conjugate().rotate(kWorldUp);
  const double upScore = length(batch.meanUp) > kTiny ? clamp01(0.5 * (1.0 + dot(up, normalized(batch.meanUp)))) : 0.5;
  return clamp01(upScore * phaseAgreement(halfTurnYaw(rotation), batch.meanYaw));
}

double orientationConformity(const Quat& rotation, const std::vector<Quat>& batch) {
  return orientationConformity(rotation, batchOrientation(batch));
}

// 1 - (angle between the box's horizontal sides and the nearest region edge, folded to [0, 45
// degrees]) / 45 degrees; 1 when the region has no edge.
double boundaryAlignment(const OrientedBox& box, const RegionShape& region) {
  std::array<double, 2> dir{};
  const double d = region.nearestEdge(box.centre.x, box.centre.y, &dir);
  if (!std::isfinite(d)) return 1.0;
  const std::complex<double> yaw = quarterTurnYaw(box.rotation);
  if (std::abs(yaw) < kTiny) return 0.5;  // standing on a corner: no side is horizontal
  const std::complex<double> edge(dir[0], dir[1]);
  // In 4-theta space a fold to [0, 45] degrees is the absolute wrapped difference in [0, pi].
  const double diff = std::fabs(std::arg(yaw / ((edge * edge) * (edge * edge))));
  return clamp01(1.0 - diff / M_PI);
}

namespace {
constexpr double kSquareInPlan = 0.9;  // shorter over longer level side
// A box's longer level side's heading (radians), and whether its level sides are alike.
std::pair<double, bool> levelHeading(const OrientedBox& b) {
  const int vertical = b.verticalAxis();
  int a = (vertical + 1) % 3, c = (vertical + 2) % 3;
  if (b.halfExtents[a] < b.halfExtents[c]) std::swap(a, c);
  const Vec3 side = b.axis(a);
  return {std::atan2(side.y, side.x), b.halfExtents[c] >= kSquareInPlan * b.halfExtents[a]};
}
}  // namespace

double alignedWith(const OrientedBox& box, const OrientedBox& under) {
  const auto [mine, squareMine] = levelHeading(box);
  const auto [theirs, squareTheirs] = levelHeading(under);
  const double turns = squareMine || squareTheirs ? 4.0 : 2.0;  // the symmetries: quarter or half turns
  const double diff = std::fabs(std::remainder(turns * (mine - theirs), 2 * M_PI));
  return clamp01(1.0 - diff / M_PI);
}

// exp(-sum(translation / itemScale + rotation)): 1 when nothing moved, 1/e after one item scale.
double disruption(const std::vector<Movement>& moved, double itemScale) {
  if (!std::isfinite(itemScale) || !(itemScale > 0))
    throw InvalidInput("disruption item scale is " + std::to_string(itemScale) + "; it must be finite and > 0");
  double sum = 0;
  for (const Movement& m : moved) sum += std::fabs(m.translation) / itemScale + std::fabs(m.rotation);
  if (std::isnan(sum)) return 0.0;  // a blown-up settle is as disruptive as it gets
  return clamp01(std::exp(-sum));
}

// Best over attractors of 0.5^(max(0, d - radius) / falloff), d the 3D distance to the centre.
double attraction(const Vec3& position, const std::vector<Attractor>& attractors) {
  if (attractors.empty()) return 1.0;
  double best = 0;
  for (std::size_t i = 0; i < attractors.size(); ++i) {
    const Attractor& a = attractors[i];
    if (!std::isfinite(a.centre.x) || !std::isfinite(a.centre.y) || !std::isfinite(a.centre.z))
      throw InvalidInput("attractor " + std::to_string(i) + " has a NaN or infinite centre");
    if (!std::isfinite(a.radius) || a.radius < 0)
      throw InvalidInput("attractor " + std::to_string(i) + " radius is " + std::to_string(a.radius) +
                         "; it must be finite and >= 0");
    if (!std::isfinite(a.falloff) || !(a.falloff > 0))
      throw InvalidInput("attractor " + std::to_string(i) + " falloff is " + std::to_string(a.falloff) +
                         "; it must be finite and > 0");
    const double beyond = std::max(0.0, length(position - a.centre) - a.radius);
    best = std::max(best, std::exp2(-beyond / a.falloff));
  }
  return clamp01(best);
}

// (1 + cos of the horizontal angle between the item's local axis and the open side) / 2; 0.5 when
// the axis points straight up or down.
double facing(const Quat& rotation, const Vec3& localAxis, const std::optional<Vec3>& openSide) {
  if (!openSide) return 1.0;
  const Vec3 open = normalized(Vec3{openSide->x, openSide->y, 0});
  if (!(length(open) > 0)) return 1.0;  // no horizontal direction given: no side
  const Vec3 a = rotation.rotate(localAxis);
  const Vec3 horizontal{a.x, a.y, 0};
  if (!(length(horizontal) > kTiny)) return 0.5;
  return clamp01(0.5 * (1.0 + dot(normalized(horizontal), open)));
}

}  // namespace patterns
}  // namespace clutter
