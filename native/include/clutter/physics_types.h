#pragma once
// The physics' settings and what a settle takes and gives: the data the job takes (fixed clutter) and
// gives (its statistics); the world that settles is physics.h's, private.
#include <array>
#include <cstdint>
#include <vector>

#include "clutter/geometry.h"
#include "clutter/patterns.h"
#include "clutter/pose.h"
#include "clutter/shape.h"

namespace clutter {

// Auto follows each item (ShapeFacts: a box where it fills its box, a cylinder where it is
// round, its hull otherwise); Box and ConvexHull use that one shape for every item.
enum class CollisionShape { Box, ConvexHull, Auto };

struct PhysicsSettings {
  double timeStep = 1.0 / 240.0;
  // 1 simulated second: a candidate still moving then slides or rocks. 120 steps saved a third
  // of the steps, but Bullet then moved 3 of 141 items of the shared library (seed 3) and a
  // pencil in 10; at 240, 1 of 145 and 1 in 80 pens (seeds 1 to 8).
  int maxSteps = 240;
  // The same for a candidate that wakes placed items: one that has not come to rest with them in
  // half a second jitters on a pile or against a neighbour to the step limit (a quarter of the
  // steps in a shop of 1,000 items), and is refused there all the same.
  int crowdedSteps = 120;
  int contactsPerPair = 16;   // with furniture; fewer let a box on a fine trimesh spin forever
  int solverIterations = 40;  // of dWorldQuickStep
  double friction = 0.5;      // below Bullet's checks (0.8), so what rests here rests there
  // No rolling friction, as in Bullet: 0.002 held a pencil 3 degrees off its face and a pen on
  // its round side, which Bullet then rolled 87 degrees onto its clip. Angular damping (per step)
  // stops the rocking instead.
  double rollingFriction = 0.0;
  double angularDamping = 0.02;
  double density = 400.0;  // kg / m^3; only ratios matter
  // Lighter items weigh this much (kg). A pen under a book is 1/50 of its mass, and QuickStep then
  // spun it about its long axis until the step limit; at 0.15 kg (a ninth of the atlas) it rests.
  // Measured on ten items a desk: settles that never came to rest fell from 34 in 691 to 5.
  double minimumMass = 0.15;
  double restLinear = 0.001;  // m/s: drifting slower (and turning slower than restAngular)
                              // over restSteps, a body rests
  double restAngular = 0.01;  // rad/s
  int restSteps = 20;         // judged by drift, not speed: over 10, a slow tip read as rest
  // Placed items this close to a candidate's box join its settle (m). On the shared room at 1,000
  // asked (seeds 1 to 3), 2 cm against 5 cm: 2.7 bodies a settle, not 3.6, a third less time,
  // 650 placed against 659, and Bullet moved 8, not 16.
  double wakeMargin = 0.02;
  double wakeDepth = 0.02;  // unless their tops lie this far below its spawn (m)
  double gridCell = 0.25;   // of the placed items' neighbourhood grid (m); the job sets it from the items' size
  // Measured on the whole shared library in a room (blender_tests/test_real_room.py): boxes
  // leave round items rolling and items perched on glasses' boxes; shapes that follow the item
  // rest as Bullet leaves them.
  CollisionShape shape = CollisionShape::Auto;
};

// One item to settle: its shape scaled to the world, its pose at spawn.
struct Body {
  OrientedBox box;         // world box at spawn (centre, rotation, half extents)
  std::vector<Vec3> hull;  // local hull points around the box centre, scaled; may be empty
  Collider collider;       // scaled; which shape the settings make of it is the world's
  std::array<bool, 6> carries{true, true, true, true, true, true};  // per die face up
};

struct SettleResult {
  Pose pose;  // the candidate's settled pose (its box centre)
  int steps = 0;
  bool rested = false;
  bool lost = false;       // stopped because the candidate's centre went where `lost` said
  double penetration = 0;  // deepest contact at the end (m)
  // How far the centre of mass lies inside the horizontal hull of the candidate's supporting
  // contacts (m); 0 or less when it rests on a line or a point, as a cylinder on its side does,
  // which only friction holds and the slightest push rolls.
  double supportMargin = 0;
  double supportHeight = 0;  // of the centre of mass over its lowest supporting contact (m)
  // For a long round item lying on its side: how far its centre lies within its line of support
  // along its axis (m); 0 otherwise.
  double lineMargin = 0;
  bool onClutter = false;        // some of its support is placed clutter
  bool onNonCarrier = false;     // some of it is clutter that carries nothing (a glass, a bottle)
  std::vector<int> woken;        // placed items that took part
  std::vector<Pose> wokenPoses;  // their poses after the settle
  std::vector<Movement> moved;   // and how far each moved
};

// What the settles cost, summed over a world's life: for finding where placement's time goes.
struct PhysicsStats {
  std::int64_t settles = 0;
  std::int64_t steps = 0;      // solver steps over all settles
  std::int64_t bodySteps = 0;  // awake dynamic bodies times steps: what QuickStep's cost follows
  std::int64_t woken = 0;      // placed items that joined a settle as bodies
  std::int64_t context = 0;    // placed items that joined a settle as static geometry
  std::int64_t unrested = 0;   // settles that ran to the step limit or fell
  std::int64_t contacts = 0;   // contact joints made over all steps
};

}  // namespace clutter
