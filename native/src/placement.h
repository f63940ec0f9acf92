#pragma once
// Placement of one item on one region (paper 4.2): a genetic algorithm over (position in the
// region, die face up, yaw), screened on a predicted rest pose, with the final choice always made
// on poses that ODE has settled.
#include <atomic>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "batches.h"
#include "clutter/patterns.h"
#include "clutter/placement_types.h"
#include "physics.h"
#include "region_map.h"
#include "visibility.h"

namespace clutter {
namespace detail {
class WorkerPool;
}

// What placing on one region needs to know about it.
struct RegionSite {
  const Region* region = nullptr;
  const RegionSampler* sampler = nullptr;
  RegionShape shape;
  double clearance = 0;    // the most free height above the region (+infinity when open)
  Vec3 seenFrom{0, 0, 0};  // AnalysedRegion::seenFrom: the side items with a facing axis face
  // The free height per cell, where the job keeps the region's map: a lamp, a bin or a sofa's back
  // over part of the region lowers it there only.
  const RegionMap* map = nullptr;
};

// An item scaled into the world: its box half extents and, optionally, hull points around the
// box centre, in its local frame.
struct ItemBody {
  Vec3 halfExtents;
  std::vector<Vec3> hull;
  Collider collider;                                                // scaled
  std::array<bool, 6> carries{true, true, true, true, true, true};  // per die face up
  std::array<FaceRest, 6> rests;                                    // per die face up, scaled
  std::array<std::vector<Vec3>, 6> baseVertices;                    // ShapeFacts', scaled
  ResolvedParams params;
  double scale = 1;     // world size over library size
  int defaultFace = 0;  // the die face that the default orientation pattern takes as upright
};
// Library item `item` at `scale` times its library size.
ItemBody itemBody(const Library& library, int item, double scale);
// The die face a flat item (see presetsFor) lies on when its broad side carries others and its
// modelled top does not (a product box, modelled standing, whose hanging tab carries nothing): so
// that it lies flat, as its kind piles; else 0, as modelled.
int defaultFace(const ItemBody& item);

// Whether a pose's yaw lies in a class's yaw range (degrees about world up, any turn of them), give
// or take kYawSlack: a settle turns items a little, and the search keeps them at the range's ends
// when the patterns prefer a yaw outside it. No range: any yaw.
constexpr double kYawSlack = 1.0;  // degrees
bool withinYawRange(const std::optional<std::array<double, 2>>& range, const Quat& rotation);

struct Genome {
  double x = 0, y = 0;  // world position of the box centre over the region
  int face = 0;         // die face up, 0..5 (dieFaceRotation)
  double yawDegrees = 0;
};

// The batch an item belongs to: the boxes of its batch-mates already placed, their hull, and the
// batch's neatness O_N (paper 4.3), which sets how many searches start from a preset pattern.
class BatchState {
 public:
  // `kin`: placed items of the item's own class on its region that carry it, in the order placed;
  // `carrying`: per box, whether it carries others as it lies (none where not given).
  explicit BatchState(std::vector<OrientedBox> boxes = {}, double neatness = 0, std::vector<OrientedBox> kin = {},
                      std::vector<char> carrying = {});
  const std::vector<OrientedBox>& boxes() const { return boxes_; }
  bool carries(std::size_t box) const { return box < carrying_.size() && carrying_[box]; }
  const std::vector<OrientedBox>& kin() const { return kin_; }
  const patterns::BatchHull& hull() const { return hull_; }
  const patterns::BatchOrientation& orientation() const { return orientation_; }
  double neatness() const { return neatness_; }
  // Whether a box in the batch lies near enough to a mate for the batch's neatness (always, with
  // no mates or at neatness 0): its centre within 1 / neatness times the sum of the two boxes'
  // largest half extents of some mate's, in plan. Else a batch's item went wherever there was
  // room when the room beside its mates was taken (on the shared room at 150, 79% of the preset
  // starts landed nowhere, seeds 1-4), across the desk: at F_N 1 (O_N 0.5; seeds 1-12) a batch's
  // spread was 0.59 of a scatter's, and 0.44 with this, which sends the item to another pick or
  // region instead.
  bool keepsTogether(const OrientedBox& box) const;

 private:
  std::vector<OrientedBox> boxes_;
  double neatness_;
  std::vector<OrientedBox> kin_;
  std::vector<char> carrying_;
  patterns::BatchHull hull_;
  patterns::BatchOrientation orientation_;
};

struct PlacementOutcome {
  bool placed = false;
  std::string reason;  // when not placed
  Genome genome;
  Body spawn;
  SettleResult settled;
  Evaluation evaluation;
  int candidatesEvaluated = 0;  // genomes the GA scored
  int candidatesSettled = 0;    // of which ODE settled
  int posesPredicted = 0;       // poses scored by prediction (screening tries every face of a genome)
  double scale = 1;             // the world scale placed: the item's, times its class's scale range's draw
};

// The paper's preset patterns (its future work), as genomes that go on from a placed batch-mate:
// on it (a stack), beside it along its narrower side (a row: books cover to cover) or its wider
// one (a grid: mugs in a cluster), and a quarter of its width along it, turned a little (a fan of
// papers). Flat items (thinnest side under kFlat of the next) take stacks, fans and rows from a
// mate lying flat and none from one standing; slender ones (pens) take none; others rows and
// grids. The GA starts a share of its population from them, in proportion to the batch's
// neatness, and still decides.
enum class Preset { Stack, Row, Grid, Fan };
// Any item that is not slender also takes a stack from a mate that carries others and whose top
// its base fits on (a take-away box on a storage box).
std::vector<Preset> presetsFor(const ItemBody& item, const OrientedBox& mate, bool mateCarries = false);
Genome presetGenome(Preset preset, const ItemBody& item, const OrientedBox& mate, int side);

// How far an item in `rotation` leans past its die face's rest on a level (radians; 0 when it
// leans less). A long round item lying on its side leans only as its axis does: it may roll to any
// turn about it. On clutter, more than kPileLevelDegrees is lying across a pile's edge.
double leanPastRest(const ItemBody& item, const Quat& rotation);

class Placer {
 public:
  Placer(PhysicsWorld& world, const RayScene& rays, const PlacementSettings& settings);
  ~Placer();
  Placer(const Placer&) = delete;
  Placer& operator=(const Placer&) = delete;

  // A spawn and what lies under its footprint: the grid offsets of the footprint samples that
  // touch the support, and whether that support is placed clutter. The body leaves out the item's
  // hull, which only settles need (settleAndScore and the outcome's spawn add it).
  struct Landing {
    Body body;
    std::vector<std::pair<int, int>> supported;
    bool onClutter = false;
  };
  // The spawn for a genome: the least height that clears what lies under its footprint; nullopt
  // when the item cannot fit under what is above the region.
  std::optional<Landing> land(const ItemBody& item, const RegionSite& site, const Genome& genome);
  // Whether a landing stands: its centre over the region and inside its support, and more than
  // 70% of its footprint held (half, on clutter). Only those are settled.
  static bool stands(const Landing& landing, const RegionSite& site);
  // Whether the pile under `box` still stands with it: at each item down the pile below the one it
  // rests on, the centre of mass of what the pile holds above that item lies kClutterMargin inside
  // its level footprint; the pile under `box` is no taller than its narrowest item is wide; and no
  // item down the pile bridges others, with none right under its centre.
  bool pileHolds(const OrientedBox& box) const;
  // Whether a landing is settled: it stands, and on clutter the pile under it holds.
  bool standsOnWhatHoldsIt(const Landing& landing, const RegionSite& site) const {
    return stands(landing, site) && (!landing.onClutter || pileHolds(landing.body.box));
  }
  // The placed item right under the box's centre, within kBaseGap; -1 for none.
  int itemUnder(const OrientedBox& box) const;
  // Whether put down on die face `face` it comes to rest near that face, by stablyHeld's rule on
  // a level (FaceRest); any face of an item that rests on none (its settles then decide).
  // Predictions on other faces are not settled.
  bool restsOn(const ItemBody& item, int face) const;
  // The screening fitness: the genome's position and yaw scored on the predicted rest pose (no
  // physics) of every die face; the best face, with its spawn and scores. nullopt when no face fits.
  struct Prediction {
    Genome genome;
    Body spawn;
    Evaluation evaluation;
  };
  std::optional<Prediction> predictBestFace(const ItemBody& item, const RegionSite& site, const BatchState& batch,
                                            const Genome& genome);
  // (world snapshot, genome) -> (settled state, score): settles from the spawn, scores the result.
  Evaluation settleAndScore(const ItemBody& item, const RegionSite& site, const BatchState& batch, const Body& spawn,
                            SettleResult& settled);
  // How deep the item in `pose` (its box centre) reaches into the furniture (m): along the
  // faces' normals, the most that the segment from its centre to a hull point (a corner
  // without a hull) passes through a face. A thin wall lets ODE's contacts push a convex through
  // it, and a settle then ends 3-8 cm into it with no deep contact (shared room, seeds 2 and 5).
  double furnitureDepth(const ItemBody& item, const Pose& pose) const;
  // Runs the GA for one item with the given budget and seed. Does not commit. Polls `context`
  // between predictions and settles, and throws Cancelled. `giveUpAfter` failed settles with
  // none acceptable, the item gives the region up (0: the settings' failedSettlesBeforeGivingUp).
  PlacementOutcome place(const ItemBody& item, const RegionSite& site, const BatchState& batch, const Budget& budget,
                         std::uint64_t seed, const Context* context = nullptr, int giveUpAfter = 0);

  PhysicsWorld& world() { return world_; }

 private:
  // The first surface, furniture or placed clutter, below each point (x, y) between top and
  // bottom (-infinity where none), and whether what is there carries others (furniture always does).
  void surfacesBelow(const std::vector<std::array<double, 2>>& points, double top, double bottom,
                     std::vector<double>& heights, std::vector<char>& carries);
  // The highest an item of that half height may reach over the site: its clearance, or the pile
  // limit (land() lowers it to the map's cells under the footprint).
  double ceiling(const RegionSite& site, double halfHeight) const;
  // The share of the item's base, in `pose`, that has something right under it.
  double baseSupport(const ItemBody& item, const Pose& pose);
  // The first of the settle's refusals that the item's pose, support and penetration alone give
  // (it cuts in, hangs over the region's edge, or is not stably held); nullptr for none.
  const char* refusedAsItLies(const ItemBody& item, const RegionSite& site, const SettleResult& settled,
                              const OrientedBox& box) const;
  // Whether a settled item is held: see kMinTipDegrees.
  bool stablyHeld(const ItemBody& item, const SettleResult& settled, const OrientedBox& box) const;
  // For a slender item, whether nudged about its long axis it settles back (see kSlender).
  bool staysPut(const ItemBody& item, const SettleResult& settled, double fallen);
  // Whether a tall carrier in `pose` on furniture has a base corner on an edge of the furniture's
  // triangles, where Bullet rocks it (see kTallCarrier).
  bool rocksOnMeshEdge(const ItemBody& item, const Pose& pose, const OrientedBox& box) const;
  // Whether some vertex of its mesh's base, in `pose`, lies right over something, within
  // kVertexGap; true without a mesh (see kVertexGap).
  bool touchesByAVertex(const ItemBody& item, const Pose& pose);
  // How far its centre of mass lies inside the base of its hull in `pose` (m).
  static double baseMargin(const ItemBody& item, const Pose& pose);
  // The scores that depend on where the box lies, then those that depend on which way it is turned.
  PatternScores scoreWhere(const ItemBody& item, const RegionSite& site, const BatchState& batch,
                           const OrientedBox& box, const std::vector<Movement>& moved);
  void scoreHow(const ItemBody& item, const RegionSite& site, const BatchState& batch, const Quat& rotation,
                PatternScores& scores);
  PhysicsWorld& world_;
  const RayScene& rays_;
  PlacementSettings settings_;
  std::atomic<int> predictions_{0};           // poses predicted in the current place()
  const Context* context_ = nullptr;          // the current place()'s, polled by its settles
  std::unique_ptr<detail::WorkerPool> pool_;  // for the screening's predictions
};

}  // namespace clutter
