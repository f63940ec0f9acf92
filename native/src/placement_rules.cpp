// What may rest where (Placer's rules): landings and their predictions, the settle and the checks
// on what it left. The GA search that calls them is placement.cpp, the only file with GAlib.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "hull.h"
#include "placement.h"

namespace clutter {

namespace {

constexpr double kSpawnGap = 0.001;  // dropped from 1 mm above its support
constexpr double kSupportTolerance = 0.002;
constexpr double kCornerAllowance = 0.005;
constexpr double kFallAllowance = 0.01;  // an item this far below its region has fallen off it
// A candidate's centre this far outside its region (m) is past the edge: it falls or ends off the
// region, and its settle stops there. At density 27% of the solver steps went to candidates
// falling off; stopping them here saved a fifth of those, with the same placements.
constexpr double kOffRegion = 0.01;
// The least horizontal length of a region's seenFrom (a mean of unit vectors) that names a side: a
// board seen from the room in front of it measures about 0.5, a table in the open near 0.
constexpr double kOneSided = 0.1;
// Footprint samples this much lower per metre from the centre still support: an item over a
// small step (a pile's edge) comes to rest tilted, not tipped. tan(7 degrees); measured on the
// desk piles, the fixed 2 mm alone predicted 69% of the landings on clutter that settled well to tip.
constexpr double kRestingTilt = 0.12;
constexpr int kFootprintSamples = 5;  // per side
// The base, as the judge sees it: the item's lowest 3 mm, held where something lies within 5 mm.
constexpr double kBaseBand = 0.003, kBaseGap = 0.005;
constexpr int kBaseSamples = 7;       // per side
constexpr double kMinTipDegrees = 5;  // the judge's Bullet tilt allowance
// An item on clutter tilted further than its face's rest on a level lies across a pile's edge,
// half on the pile: in the demo a paper stack so, 4 degrees, slid 2 cm in Bullet with what it bore.
constexpr double kPileLevelDegrees = 2;
// A narrow item's centre this share of its half width inside its support (minSupportMargin where
// that is less): a pencil on its hexagon's face rests 2.6 mm inside; a pen on its clip and body
// 1.2 mm inside passed at a quarter, and Bullet rolled it over.
constexpr double kNarrowMargin = 0.4;
// A slender item (longest half extent this many times the next) is nudged kNudgeDegrees about
// its long axis each way after its settle, and must come back: a pen balanced on its clip's edge
// rested in ODE, and Bullet rolled it 87 degrees.
constexpr double kSlender = 4, kNudgeDegrees = 3;
// The judge calls an item floating when no vertex of its mesh lies within 2 mm of anything. Face
// down on a smaller carrier, an item overhangs it where its vertices are, on its outline: a
// storage box on its end on a lying product box read 3.2 mm off (shared room, seed 9). Measured
// straight down, so never nearer than the judge finds it.
constexpr double kVertexGap = 0.0015;
constexpr double kClutterMargin = 0.01;  // m: on clutter, how far the centre of mass lies inside its support
// Blender's Bullet (the judge's) rocks a convex hull whose base corner lies within a few mm of an
// edge of the furniture's triangles (their boundary or a diagonal inside a top), and a tall
// carrier's lid then shakes off what it carries. Shared room at 150, seeds 1-12: a storage box
// (19 cm) alone on a desk, its corner 0.5 mm from the top's diagonal, moved 8 mm and turned 2.3
// degrees, and 0.1 mm once 1 cm away; shifted about it by up to 8 mm, it moved over 1 cm in 4 of
// the 11 shifts with a corner within 2 mm of an edge and in none of the 14 beyond. Of the 9
// storage boxes with a corner within 2 mm that carried, 2 had all they carried moved (7 items);
// of the 21 lower carriers so (books, pads, product boxes lying), none.
constexpr double kTallCarrier = 0.1;      // m: its top over its base
constexpr double kEdgeClearance = 0.003;  // m: from its base corners to a furniture edge
constexpr double kLevelBand = 0.002;      // m: the furniture edges at its base's height
// The judge's Bullet collides convex hulls, and a hull reaches where its mesh does not: on the
// shop at 1,000 (seed 1) a 42 cm globe under a shelf's C-channel beam cleared it by its mesh, but
// the beam's lower edge lay 0.23 mm inside its hull, and in the first frame Bullet squeezed it
// 12.7 mm sideways. Shifted about, it stayed put with about 2 mm between its hull and the beam.
constexpr double kWedgeGap = 0.002;  // m

Quat rotationOf(const Genome& g) {
  return Quat::fromAxisAngle(kWorldUp, g.yawDegrees * M_PI / 180.0) * dieFaceRotation(g.face);
}

// A die face that rolls further than this to rest (FaceRest) is not a rest on that face: a plate
// on its rim falls flat, somewhere else. On the shared room (200 asked), settles of faces that
// roll 3 to 15 degrees were acceptable 14 times in 381, and of those that roll further never;
// of those that roll less, 311 in 894.
constexpr double kMaxRestTilt = 3 * M_PI / 180;
// An item that is not a box is turned this much about its longest axis at spawn: put down
// exactly on an edge of its hull (a pencil's hexagon, a can's polygon), it would balance there in
// ODE, where the slightest push, and Bullet, roll it onto a face.
constexpr double kRollDegrees = 3;
Quat rotationOf(const Genome& g, const ItemBody& item) {
  const Quat r = rotationOf(g);
  if (item.collider.kind == ColliderKind::Box) return r;
  const Vec3& h = item.halfExtents;
  const Vec3 axis = unitAxis(largestAxis(h));
  return r * Quat::fromAxisAngle(axis, kRollDegrees * M_PI / 180.0);
}

double verticalHalfExtent(const OrientedBox& b) {
  double h = 0;
  for (int i = 0; i < 3; ++i) h += std::fabs(b.axis(i).z) * b.halfExtents[i];
  return h;
}

// The corners of the item's hull (else its box) in `pose` within `band` of the lowest, in XY;
// `low` is the lowest height.
std::vector<std::array<double, 2>> basePoints(const ItemBody& item, const Pose& pose, double band, double& low) {
  std::vector<Vec3> corners;
  if (item.hull.size() >= 4) {
    for (const Vec3& p : item.hull) corners.push_back(pose.position + pose.rotation.rotate(p));
  } else {
    for (const Vec3& c : OrientedBox{pose.position, pose.rotation, item.halfExtents}.corners()) corners.push_back(c);
  }
  low = INFINITY;
  for (const Vec3& c : corners) low = std::min(low, c.z);
  std::vector<std::array<double, 2>> base;
  for (const Vec3& c : corners)
    if (c.z < low + band) base.push_back({c.x, c.y});
  return base;
}

// The smaller of the box's half extents along its two most horizontal axes.
double narrowestHalfWidth(const OrientedBox& b) {
  const int vertical = b.verticalAxis();
  return std::min(b.halfExtents[(vertical + 1) % 3], b.halfExtents[(vertical + 2) % 3]);
}

// The least a centre of mass may lie inside its support: kNarrowMargin of a narrow item's half
// width, at most `setting` (minSupportMargin).
double leastMargin(const OrientedBox& box, double setting) {
  return std::min(setting, kNarrowMargin * narrowestHalfWidth(box));
}
// How far inside its support a centre of mass this high must lie for a tilt of kMinTipDegrees
// not to tip it.
double tipMargin(double height) { return std::tan(kMinTipDegrees * M_PI / 180) * height; }

// Points over the box's footprint on a grid in its two most horizontal axes, with grid offsets.
struct FootprintPoint {
  double x, y;
  int u, v;
};
std::vector<FootprintPoint> footprint(const OrientedBox& b) {
  const int vertical = b.verticalAxis();
  const int a = (vertical + 1) % 3, c = (vertical + 2) % 3;
  const Vec3 ea = b.axis(a) * (0.95 * b.halfExtents[a]), ec = b.axis(c) * (0.95 * b.halfExtents[c]);
  std::vector<FootprintPoint> points;
  const int half = kFootprintSamples / 2;
  for (int u = -half; u <= half; ++u)
    for (int v = -half; v <= half; ++v) {
      const Vec3 p = b.centre + ea * (double(u) / half) + ec * (double(v) / half);
      points.push_back({p.x, p.y, u, v});
    }
  return points;
}

// What the site's map holds under the points (no map: nothing): the least free height of its
// cells (a lamp, a bin or a sofa's back over part of the region lowers it there only), their
// highest support, and whether what stands highest carries.
struct MapUnder {
  double ceiling = INFINITY;
  double support = -INFINITY;
  bool carries = true;
};
MapUnder mapUnder(const RegionSite& site, const std::vector<FootprintPoint>& points) {
  MapUnder under;
  if (site.map)
    for (const FootprintPoint& p : points)
      if (const RegionMap::Cell* c = site.map->cellAt(p.x, p.y); c && c->standing != RegionMap::kOutside) {
        under.ceiling = std::min(under.ceiling, c->ceiling - 1e-4);
        if (c->support > under.support) under.support = c->support, under.carries = c->carries;
      }
  return under;
}

// Whether the centre (0, 0) lies in the closed convex hull of the supported grid offsets (on its
// boundary too: over a line of support the item may rest, and its settle judges that).
bool centreSupported(const std::vector<std::pair<int, int>>& supported) {
  std::vector<std::array<double, 2>> points;
  for (const auto& s : supported) points.push_back({static_cast<double>(s.first), static_cast<double>(s.second)});
  return convexHullContains2D(std::move(points), {0.0, 0.0});
}

constexpr double kFlat = 0.35;        // thinnest side over the next, under which an item is flat (a pad, a plate)
constexpr double kPresetGap = 0.005;  // m between a row's or a grid's item and its mate
constexpr double kFanDegrees = 20.0;  // the turn of a fan's next sheet

}  // namespace

std::vector<Preset> presetsFor(const ItemBody& item, const OrientedBox& mate, bool mateCarries) {
  const std::array<double, 3> d = sortedComponents(item.halfExtents);
  // Pens and pencils side by side: Bullet rolled 2 of 10 in the shared room (test_real_room.py).
  if (d[2] >= kSlender * d[1]) return {};
  if (d[0] >= kFlat * d[1]) {
    // A stack turned as the mate is, on the mate's face: its base there within the mate's top.
    const int axis = mate.verticalAxis();
    const double a = item.halfExtents[(axis + 1) % 3], b = item.halfExtents[(axis + 2) % 3];
    const bool fits = a <= mate.halfExtents[(axis + 1) % 3] && b <= mate.halfExtents[(axis + 2) % 3];
    if (mateCarries && fits) return {Preset::Row, Preset::Grid, Preset::Stack};
    return {Preset::Row, Preset::Grid};
  }
  // Books standing free in a row: Bullet knocked over a row of six in the shared room at 400 items.
  const double up = mate.halfExtents[mate.verticalAxis()];
  const bool lying = up <= std::min({mate.halfExtents.x, mate.halfExtents.y, mate.halfExtents.z});
  return lying ? std::vector<Preset>{Preset::Stack, Preset::Fan, Preset::Row} : std::vector<Preset>{};
}

Genome presetGenome(Preset preset, const ItemBody& item, const OrientedBox& mate, int side) {
  const int face = faceUp(mate.rotation.conjugate().rotate(kWorldUp));
  // The mate's heading: its turn less its die face, as rotationOf composes them.
  const Vec3 heading = (mate.rotation * dieFaceRotation(face).conjugate()).rotate({1, 0, 0});
  Genome g{mate.centre.x, mate.centre.y, face, std::fmod(std::atan2(heading.y, heading.x) * 180 / M_PI + 360.0, 360.0)};
  if (preset == Preset::Stack) return g;
  // The mate's two level axes, the narrower first; the item turned alike spans its own half
  // extents along them.
  const int vertical = mate.verticalAxis();
  int narrow = (vertical + 1) % 3, wide = (vertical + 2) % 3;
  if (mate.halfExtents[narrow] > mate.halfExtents[wide]) std::swap(narrow, wide);
  Vec3 offset;
  if (preset == Preset::Fan) {
    offset = mate.axis(wide) * (0.5 * mate.halfExtents[wide] * side);
    g.yawDegrees = std::fmod(g.yawDegrees + side * kFanDegrees + 360.0, 360.0);
  } else {
    const int along = preset == Preset::Row ? narrow : wide;
    offset = mate.axis(along) * ((mate.halfExtents[along] + item.halfExtents[along] + kPresetGap) * side);
  }
  g.x += offset.x;
  g.y += offset.y;
  return g;
}

int defaultFace(const ItemBody& item) {
  const Vec3& h = item.halfExtents;
  const int thin = h.x <= h.y && h.x <= h.z ? 0 : (h.y <= h.z ? 1 : 2);
  const double next = std::min(h[(thin + 1) % 3], h[(thin + 2) % 3]);
  if (thin == 2 || item.carries[0] || h[thin] >= kFlat * next) return 0;
  const int face = thin == 0 ? 2 : 4;  // +X or +Y up
  if (item.carries[static_cast<std::size_t>(face)]) return face;
  return item.carries[static_cast<std::size_t>(face + 1)] ? face + 1 : 0;
}

// rotationOf turns die faces about X (0, 1, 4, 5) or Y (2, 3), so one of those local axes stays
// level and its heading is the yaw (less a quarter turn for Y).
bool withinYawRange(const std::optional<std::array<double, 2>>& range, const Quat& rotation) {
  if (!range) return true;
  const Vec3 x = rotation.rotate({1, 0, 0}), y = rotation.rotate({0, 1, 0});
  const double yaw = std::fabs(x.z) < 0.5 ? std::atan2(x.y, x.x) * 180 / M_PI : std::atan2(y.y, y.x) * 180 / M_PI - 90;
  // How far past the range's low end the heading lies, in [0, 360).
  const double past = yaw - (*range)[0] - 360.0 * std::floor((yaw - (*range)[0]) / 360.0);
  return past <= (*range)[1] - (*range)[0] + kYawSlack || past >= 360.0 - kYawSlack;
}

void Placer::surfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                           std::vector<double>& heights, std::vector<char>& carries) {
  const double reach = top - bottom;
  world_.placedSurfacesBelow(points, top, bottom, heights, carries);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double item = heights[i];
    // Furniture under a placed item changes nothing here, so the ray need not pass the item's top
    // (give or take the rounding of top - d); Embree then skips what lies below.
    const double d = rays_.firstHit({points[i][0], points[i][1], top}, {0, 0, -1}, nullptr,
                                    std::min(reach, top - item) + 1e-9 * (1 + std::fabs(top)));
    const double furniture = d <= reach ? top - d : -INFINITY;
    if (!(item > furniture)) carries[i] = 1;
    heights[i] = std::max(furniture, item);
  }
}

double Placer::ceiling(const RegionSite& site, double halfHeight) const {
  const double pile = site.shape.height + std::max(settings_.maxPileHeight, 2 * halfHeight + 0.01);
  return std::isfinite(site.clearance) ? std::min(pile, site.shape.height + site.clearance - 1e-4) : pile;
}

double Placer::baseSupport(const ItemBody& item, const Pose& pose) {
  double low = 0;
  const std::vector<std::array<double, 2>> hull = convexHull2D(basePoints(item, pose, kBaseBand, low));
  if (hull.size() < 3) return 1;  // a base of no area: the support margin judges it
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& p : hull) {
    x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]);
    y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  }
  std::vector<std::array<double, 2>> inside;
  for (int i = 0; i < kBaseSamples; ++i)
    for (int j = 0; j < kBaseSamples; ++j) {
      const double x = x0 + (x1 - x0) * (i + 0.5) / kBaseSamples, y = y0 + (y1 - y0) * (j + 0.5) / kBaseSamples;
      if (convexHullContains2D(hull, {x, y})) inside.push_back({x, y});
    }
  std::vector<double> heights;
  std::vector<char> carries;
  surfacesBelow(inside, low + 0.001, low - kBaseGap, heights, carries);
  const auto held = std::count_if(heights.begin(), heights.end(), [](double h) { return h > -INFINITY; });
  return inside.empty() ? 1.0 : static_cast<double>(held) / static_cast<double>(inside.size());
}

std::optional<Placer::Landing> Placer::land(const ItemBody& item, const RegionSite& site, const Genome& genome) {
  Landing landing;
  Body& body = landing.body;
  body.box = {{genome.x, genome.y, site.shape.height}, rotationOf(genome, item), item.halfExtents};
  body.collider = item.collider;
  body.carries = item.carries;
  const double hz = verticalHalfExtent(body.box);
  const double base = site.shape.height;
  const std::vector<FootprintPoint> points = footprint(body.box);
  const MapUnder mapped = mapUnder(site, points);
  const double ceiling = std::min(this->ceiling(site, hz), mapped.ceiling);
  // What the map shows under the footprint refuses at once what the rays would: the highest
  // clutter there carries nothing (a glass, a bottle), or leaves no room for the item under the
  // ceiling. On the shop at 1,000 asked, a third of the failed searches landed nothing, each
  // casting its rays for ~220 candidates.
  if (!mapped.carries || mapped.support + 2 * hz > ceiling) return std::nullopt;
  std::vector<std::array<double, 2>> where;
  for (const FootprintPoint& p : points) where.push_back({p.x, p.y});
  std::vector<double> heights;
  std::vector<char> carriesAt;
  surfacesBelow(where, ceiling, base - 0.05, heights, carriesAt);
  double support = -std::numeric_limits<double>::infinity();
  bool carried = true;  // by what lies highest under it
  for (std::size_t i = 0; i < points.size(); ++i)
    if (heights[i] > support) {
      support = heights[i];
      carried = carriesAt[i];
    }
  // An item the rays missed (under a corner between samples) still bars the way down.
  bool cornerCarries = true;
  const double cornered = world_.highestItemUnder(body.box, ceiling, &cornerCarries);
  if (cornered > support + kCornerAllowance) {
    support = cornered;
    carried = cornerCarries;
  }
  if (!carried) return std::nullopt;            // on a glass, a bottle or anything else that carries nothing
  if (!std::isfinite(support)) support = base;  // nothing below: it will fall, and scoring says so
  if (support + 2 * hz > ceiling) return std::nullopt;
  body.box.centre.z = support + hz + kSpawnGap;
  double radius = 0;
  for (const FootprintPoint& p : points) radius = std::max(radius, std::hypot(p.x - genome.x, p.y - genome.y));
  const double tolerance = std::max(kSupportTolerance, kRestingTilt * radius);
  // On clutter where a placed item's top is what holds it: highestItemUnder reaches down to any
  // item below the footprint (a shelf's further down), which holds nothing here.
  landing.onClutter = cornered >= support - tolerance;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (heights[i] >= support - tolerance) landing.supported.push_back({points[i].u, points[i].v});
  return landing;
}

bool Placer::stands(const Landing& landing, const RegionSite& site) {
  const Vec3& c = landing.body.box.centre;
  // Tipping: the support under the footprint must surround the centre of mass. And it must hold
  // enough of the footprint. On furniture, more than 70%: what is not held hangs over the
  // region's edge or a step down. On the shop at 1,000 asked (seed 1), of 375 settles of such
  // landings held under 70%, 14 were acceptable, and most slid or rocked to the step limit or
  // fell. On clutter, more than half: a book on a smaller book is held only where they meet. Of
  // 211 settles there held from a third to 60%, 9 were acceptable, but 60% lost piles: on the
  // shared room at 150 (seeds 1-12, measured with f3e3f12, whose fix 5320b47 restored) on items fell from 221
  // to 177 and own kind from 69 to 56, and Bullet moved 9 against 5; at 64% figure 8's piles
  // spread (Job.Figure8DeskClutterFormsLoosePilesOnTheDesk: 0.56). A third, once batches of a kind
  // put their carriers first, let a clipboard and a storage box rest on product boxes that held
  // 38% and 54% of their bases, every vertex of theirs over 2 mm clear of it (floating), and
  // Bullet moved 14 of 1,767 against 9 with half (seeds 1-12 again).
  const std::size_t samples = kFootprintSamples * kFootprintSamples, held = landing.supported.size();
  return site.shape.contains(c.x, c.y) && centreSupported(landing.supported) &&
         (landing.onClutter ? 2 * held > samples : 10 * held > 7 * samples);
}

int Placer::itemUnder(const OrientedBox& box) const {
  // From just under its lowest point: a placed item's own box would answer from inside it.
  const double bottom = box.centre.z - verticalHalfExtent(box) - 1e-5;
  std::vector<double> height;
  std::vector<char> carries;
  std::vector<int> under;
  world_.placedSurfacesBelow({{box.centre.x, box.centre.y}}, bottom, bottom - kBaseGap, height, carries, &under);
  return under[0];
}

bool Placer::pileHolds(const OrientedBox& box) const {
  // A settle wakes only a pile's top (participants), so a pile leaning a little more at each item
  // rested at every settle: on figure 8's desk (seed 11) one grew to 11 items, 33 cm, and the
  // final settle brought 6 of them down.
  // The pile under an item is no taller than its narrowest item is wide, as a carrier is
  // (measureShape): in the judge's Bullet each level rises by twice the margin and the top
  // jitters, and a neat pile of five of the shared book (17 cm on 13.5 cm) moved its top 10.5 mm.
  constexpr int kDeepest = 64;  // items: a bound on the walk, far past any pile's height
  Vec3 weighted = box.centre * box.volume();
  double mass = box.volume();
  OrientedBox on = box;
  const double base = box.centre.z - verticalHalfExtent(box);
  double narrowest = INFINITY;
  for (int depth = 0; depth < kDeepest; ++depth) {
    const int under = itemUnder(on);
    if (under < 0) {
      const double bottom = on.centre.z - verticalHalfExtent(on);
      // Nothing right under a placed item's centre, but clutter under its base: it bridges others
      // (a pad across two books), and this walk cannot weigh what they hold. Room at 150, seed 9:
      // a pen tidy on such a pad's overhang tipped it, and the final settle brought down five.
      // Below its own top, or a sheet thinner than the tolerance would find itself.
      const double below = std::min(bottom + kSupportTolerance, on.centre.z + verticalHalfExtent(on) - 1e-5);
      if (depth > 0 && world_.highestItemUnder(on, below) >= bottom - kBaseGap) return false;
      return base - bottom <= 2 * narrowest;  // on furniture
    }
    const OrientedBox& u = world_.itemBox(under);
    narrowest = std::min(narrowest, narrowestHalfWidth(u));
    if (depth > 0) {  // on the item right under it the rules of a settle judge the margin
      const Vec3 local = u.rotation.conjugate().rotate(weighted * (1 / mass) - u.centre);
      const int vertical = u.verticalAxis();
      for (int a = 0; a < 3; ++a)
        if (a != vertical && std::fabs(local[a]) > u.halfExtents[a] - kClutterMargin) return false;
    }
    weighted = weighted + u.centre * u.volume();
    mass += u.volume();
    on = u;
  }
  return true;
}

PatternScores Placer::scoreWhere(const ItemBody& item, const RegionSite& site, const BatchState& batch,
                                 const OrientedBox& box, const std::vector<Movement>& moved) {
  const PatternWeights& w = item.params.patterns;
  PatternScores s;
  s.containment = patterns::containment(box, site.shape);
  if (w.positional > 0) s.positional = patterns::positionalConformity(box, batch.hull());
  if (w.boundaryAlignment > 0) {
    s.boundaryAlignment = patterns::boundaryAlignment(box, site.shape);
    // On a placed item, squared to it is squared: scored by the region's edges alone, a pile on a
    // mate that was not squared scored low, and a squared place beside it won.
    if (const int under = itemUnder(box); under >= 0)
      s.boundaryAlignment = std::max(s.boundaryAlignment, patterns::alignedWith(box, world_.itemBox(under)));
  }
  s.disruption = patterns::disruption(moved, 2.0 * length(item.halfExtents));
  if (w.attractor > 0) s.attractor = patterns::attraction(box.centre, settings_.attractors);
  return s;
}

void Placer::scoreHow(const ItemBody& item, const RegionSite& site, const BatchState& batch, const Quat& rotation,
                      PatternScores& s) {
  const PatternWeights& w = item.params.patterns;
  // An item that lies on another face by default still stands as modelled before it stands on an
  // end: a product box lies flat, else stands, and seldom stands on its end.
  s.defaultOrientation = patterns::defaultOrientation(rotation);
  if (item.defaultFace != 0)
    s.defaultOrientation = (2 * patterns::defaultOrientation(rotation * dieFaceRotation(item.defaultFace).conjugate()) +
                            s.defaultOrientation) /
                           3;
  if (w.orientationConformity > 0)
    s.orientationConformity = patterns::orientationConformity(rotation, batch.orientation());
  if (w.facing > 0 && item.params.facingAxis >= 0) {
    static const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    // The side the region is seen from, where it is seen from one side more than the others; a
    // region seen alike from all round (a table in the open) asks no way.
    const Vec3 open{site.seenFrom.x, site.seenFrom.y, 0};
    s.facing = patterns::facing(rotation, axes[item.params.facingAxis],
                                length(open) > kOneSided ? std::optional<Vec3>(open) : std::nullopt);
  }
}

std::optional<Placer::Prediction> Placer::predictBestFace(const ItemBody& item, const RegionSite& site,
                                                          const BatchState& batch, const Genome& genome) {
  std::optional<Prediction> best;
  // Opposite faces (0-1, 2-3, 4-5) differ by a half turn about a box axis: the same box in the
  // world, so one landing and one set of where-scores serve both. A pair's fitness cannot exceed
  // its bound (where-scores at 1), so pairs are tried best bound first, and a pair
  // whose bound is below the best face found is not landed at all: same result, fewer rays.
  std::array<std::pair<double, int>, 3> pairs;
  for (int k = 0; k < 3; ++k) {
    double bound = 0;
    for (int face = 2 * k; face < 2 * k + 2; ++face) {
      PatternScores s;
      scoreHow(item, site, batch, rotationOf({genome.x, genome.y, face, genome.yawDegrees}), s);
      bound = std::max(bound, weightedFitness(s, item.params.patterns));
    }
    pairs[static_cast<std::size_t>(k)] = {-bound, 2 * k};
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [negativeBound, pair] : pairs) {
    if (best && -negativeBound < best->evaluation.fitness) break;
    Genome g = genome;
    g.face = pair;
    const std::optional<Landing> landing = land(item, site, g);
    if (!landing) continue;
    OrientedBox rest = landing->body.box;
    rest.centre.z -= kSpawnGap;
    // A landing on placed clutter is predicted to disturb nothing, as one on furniture is: the
    // settle measures what it pushes. Expecting some ranked every pile behind the furniture's
    // poses, so piles were seldom settled, and seldom made.
    PatternScores where = scoreWhere(item, site, batch, rest, {});
    const bool stable = standsOnWhatHoldsIt(*landing, site) && batch.keepsTogether(rest);
    for (int face = pair; face < pair + 2; ++face) {
      g.face = face;
      Evaluation e;
      e.scores = where;
      const Quat rotation = rotationOf(g, item);
      scoreHow(item, site, batch, rotation, e.scores);
      e.fitness = weightedFitness(e.scores, item.params.patterns);
      e.acceptable = stable && restsOn(item, face);
      if (!e.acceptable) e.fitness *= 0.5;  // may tip or fall: keep it, but behind stable poses
      ++predictions_;
      // Ties go to the lower face, as if the faces were tried in order.
      if (best && !(e.fitness > best->evaluation.fitness ||
                    (e.fitness == best->evaluation.fitness && face < best->genome.face)))
        continue;
      best = Prediction{g, landing->body, e};
      best->spawn.box.rotation = rotation;
    }
  }
  return best;
}

double leanPastRest(const ItemBody& item, const Quat& rotation) {
  if (item.collider.mayLie) {
    const double rise = std::fabs(OrientedBox{{}, rotation, item.halfExtents}.axis(item.collider.axis).z);
    if (rise < std::sqrt(0.5)) return std::asin(rise);
  }
  const Vec3 up = rotation.conjugate().rotate(kWorldUp);
  const int face = faceUp(up);
  const double along = dot(up, dieFaceRotation(face).conjugate().rotate(kWorldUp));  // the face's side
  return std::max(0.0, std::acos(std::clamp(along, -1.0, 1.0)) - item.rests[static_cast<std::size_t>(face)].tilt);
}

const char* Placer::refusedAsItLies(const ItemBody& item, const RegionSite& site, const SettleResult& settled,
                                    const OrientedBox& box) const {
  if (settled.penetration > settings_.maxPenetration) return "cuts into something";
  if (patterns::containment(box, site.shape) < settings_.minContainment) return "hangs over its region's edge";
  if (!stablyHeld(item, settled, box)) return "balances on an edge or a line";
  return nullptr;
}

bool Placer::stablyHeld(const ItemBody& item, const SettleResult& settled, const OrientedBox& box) const {
  const double margin = leastMargin(box, settings_.minSupportMargin);
  // A long round item on its side rests along its line of support, and rolls nowhere on a level
  // (furniture, not a pile, whose tops lean).
  if (!settled.onClutter && settled.lineMargin >= margin) return true;
  // Else its centre lies inside its support, and far enough that a tilt of kMinTipDegrees does
  // not tip it: a folder on its edge is inside, but the judge's Bullet knocks it over. On
  // furniture, which is flat, the support is the base itself: ODE gives a convex hull a contact
  // or two a triangle, which put a pencil lying on its hexagon's face on a line.
  double support = settled.supportMargin;
  if (!settled.onClutter) support = std::max(support, baseMargin(item, settled.pose));
  // On clutter, whose tops are boxes that real lids round off at their edges, a centre some
  // millimetres inside is not enough: a can 7 mm inside a storage box's edge fell in Bullet.
  const double onClutter = settled.onClutter ? kClutterMargin : 0.0;
  return support >= std::max({margin, onClutter, tipMargin(settled.supportHeight)});
}

bool Placer::restsOn(const ItemBody& item, int face) const {
  const auto rests = [&](int f) {
    const FaceRest& r = item.rests[static_cast<std::size_t>(f)];
    const OrientedBox box{{0, 0, 0}, dieFaceRotation(f), item.halfExtents};
    const double margin = leastMargin(box, settings_.minSupportMargin);
    return r.tilt <= kMaxRestTilt && (r.lying >= margin || r.inside >= std::max(margin, tipMargin(r.height)));
  };
  if (rests(face)) return true;
  for (int f = 0; f < 6; ++f)
    if (rests(f)) return false;
  return true;
}

double Placer::furnitureDepth(const ItemBody& item, const Pose& pose) const {
  double deepest = 0;
  const auto measure = [&](const Vec3& out) {  // from the centre to a point of the item
    const double reach = length(out);
    if (!(reach > 0)) return;
    const Vec3 along = out * (1 / reach);
    Vec3 normal;
    const double hit = rays_.firstHit(pose.position, along, nullptr, reach, &normal);
    if (hit < reach) deepest = std::max(deepest, (reach - hit) * std::fabs(dot(along, normal)));
  };
  if (item.hull.empty())
    for (const Vec3& c : OrientedBox{pose.position, pose.rotation, item.halfExtents}.corners())
      measure(c - pose.position);
  for (const Vec3& p : item.hull) measure(pose.rotation.rotate(p));
  return deepest;
}

bool Placer::rocksOnMeshEdge(const ItemBody& item, const Pose& pose, const OrientedBox& box) const {
  const int face = faceUp(pose.rotation.conjugate().rotate(kWorldUp));
  // As the mesh's carry rule (measureShape) has it, one taller than wide carries nothing: so for
  // an item without a mesh too.
  const double height = 2 * verticalHalfExtent(box);
  if (!item.carries[static_cast<std::size_t>(face)] || height < kTallCarrier || height > 2 * narrowestHalfWidth(box))
    return false;
  double low = 0;
  const std::vector<std::array<double, 2>> base = convexHull2D(basePoints(item, pose, kRestBand, low));
  return world_.nearLevelEdge(base, low, kLevelBand, kEdgeClearance);
}

bool Placer::touchesByAVertex(const ItemBody& item, const Pose& pose) {
  const int face = faceUp(pose.rotation.conjugate().rotate(kWorldUp));
  const std::vector<Vec3>& base = item.baseVertices[static_cast<std::size_t>(face)];
  if (base.empty()) return true;
  std::vector<Vec3> placed;
  double low = INFINITY;
  for (const Vec3& v : base) {
    placed.push_back(pose.position + pose.rotation.rotate(v));
    low = std::min(low, placed.back().z);
  }
  std::vector<std::array<double, 2>> points;
  std::vector<double> heights, zs;
  for (const Vec3& p : placed)
    if (p.z <= low + kSupportTolerance) points.push_back({p.x, p.y}), zs.push_back(p.z);
  std::vector<char> carries;
  surfacesBelow(points, low + kSupportTolerance + kSpawnGap, low - kVertexGap, heights, carries);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (zs[i] - heights[i] <= kVertexGap) return true;
  return false;
}

double Placer::baseMargin(const ItemBody& item, const Pose& pose) {
  if (item.hull.size() < 4) return 0;  // a box: its contacts are its corners
  double low = 0;
  const std::vector<std::array<double, 2>> base = basePoints(item, pose, kRestBand, low);
  const Vec3 centre = pose.position + pose.rotation.rotate(item.collider.massCentre);
  return convexHullMargin2D(base, {centre.x, centre.y});
}

Evaluation Placer::settleAndScore(const ItemBody& item, const RegionSite& site, const BatchState& batch,
                                  const Body& spawn, SettleResult& settled) {
  // Below this its bottom is surely more than the allowance under the region: it fell off.
  const double fallen = site.shape.height - kFallAllowance;
  Body body = spawn;
  body.hull = item.hull;  // landings leave it out: only a settle needs it
  const auto offRegion = [&site](const Vec3& c) {
    return !site.shape.contains(c.x, c.y) && site.shape.nearestEdge(c.x, c.y, nullptr) > kOffRegion;
  };
  // A settle still under way that lies as it would be refused at rest rocks on an edge, hangs over
  // the region's edge or cuts in, and is stopped (see PhysicsWorld::settle).
  const auto refused = [&](const SettleResult& now) {
    return refusedAsItLies(item, site, now, {now.pose.position, now.pose.rotation, item.halfExtents}) != nullptr;
  };
  settled = world_.settle(body, fallen, context_, offRegion, refused);
  OrientedBox box{settled.pose.position, settled.pose.rotation, item.halfExtents};
  Evaluation e;
  e.scores = scoreWhere(item, site, batch, box, settled.moved);
  scoreHow(item, site, batch, box.rotation, e.scores);
  e.fitness = weightedFitness(e.scores, item.params.patterns);
  const double bottom = box.centre.z - verticalHalfExtent(box), top = box.centre.z + verticalHalfExtent(box);
  if (bottom < fallen || settled.lost)
    e.problem = "fell off its region";
  else if (!settled.rested)
    e.problem = "did not come to rest";
  else if (const char* problem = refusedAsItLies(item, site, settled, box))
    e.problem = problem;
  else if (settled.onNonCarrier)
    e.problem = "rests on an item that carries nothing";
  else if (!settled.onClutter && rocksOnMeshEdge(item, settled.pose, box))
    e.problem = "a tall carrier with a base corner on an edge of the furniture's mesh";
  else if (settled.onClutter && baseSupport(item, settled.pose) < settings_.minBaseSupport)
    e.problem = "perched: its base is mostly over air";
  else if (settled.onClutter && !touchesByAVertex(item, settled.pose))
    e.problem = "overhangs what holds it wherever its mesh has a vertex";
  else if (settled.onClutter && leanPastRest(item, box.rotation) > kPileLevelDegrees * M_PI / 180)
    e.problem = "lies tilted across a pile's edge";
  else if (settled.onClutter && !pileHolds(box))
    e.problem = "would tip the pile under it";
  else if (top > site.shape.height + std::max(settings_.maxPileHeight, top - bottom + 0.01) + kSpawnGap)
    e.problem = "would pile higher than allowed";
  else if (!site.shape.contains(box.centre.x, box.centre.y))
    e.problem = "ended off its region";
  else if (std::isfinite(site.clearance) && top > site.shape.height + site.clearance)
    e.problem = "does not fit under what is above";
  else if (!withinYawRange(item.params.yawRange, box.rotation))
    e.problem = "turned out of its class's yaw range";
  // Before the costlier checks below (rays, collisions, a nudge): a straying pose is refused anyway.
  if (e.problem.empty() && !batch.keepsTogether(box)) e.problem = "strays from its batch";
  if (e.problem.empty() && furnitureDepth(item, settled.pose) > settings_.maxPenetration)
    e.problem = "cuts into the furniture";
  // Bullet, which collides hulls, squeezes an item out sideways from under furniture that comes
  // within kWedgeGap of its hull from above.
  if (e.problem.empty() && world_.pressedFromAbove(body, settled.pose, kWedgeGap))
    e.problem = "wedged under the furniture above";
  if (e.problem.empty() && !staysPut(item, settled, fallen)) e.problem = "rolls over when nudged";
  e.acceptable = e.problem.empty();
  return e;
}

bool Placer::staysPut(const ItemBody& item, const SettleResult& settled, double fallen) {
  const Vec3& h = item.halfExtents;
  const std::array<double, 3> d = sortedComponents(h);
  if (d[2] < kSlender * d[1]) return true;
  const Vec3 axis = unitAxis(largestAxis(h));
  for (const double sign : {1.0, -1.0}) {
    Body nudged;
    nudged.box = {settled.pose.position + Vec3{0, 0, kSpawnGap},
                  settled.pose.rotation * Quat::fromAxisAngle(axis, sign * kNudgeDegrees * M_PI / 180.0),
                  item.halfExtents};
    nudged.hull = item.hull;
    nudged.collider = item.collider;
    nudged.carries = item.carries;
    const SettleResult again = world_.settle(nudged, fallen, context_);
    if (!again.rested || again.pose.rotation.angleTo(settled.pose.rotation) > kNudgeDegrees * M_PI / 180.0)
      return false;
  }
  return true;
}

}  // namespace clutter
