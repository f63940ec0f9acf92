#pragma once
// Placement's settings, its GA budget and the score of a placed item: the data the job takes and
// gives; the Placer that uses them is placement.h's, private.
#include <string>
#include <vector>

#include "clutter/patterns.h"

namespace clutter {

// The GA's processing budget for one item; batches.h's budgetFor sets it from its batch's neatness.
struct Budget {
  int population = 12;
  int generations = 12;
};

struct PlacementSettings {
  bool screening = true;  // false: settle every candidate (slow; the reference for screening)
  // Settle at most one candidate in this many (screened search). The predictions are close
  // enough that 1 in 40 placed as well as 1 in 10 on the figure 8 desk (paired over 30 seeds:
  // 101.2% and 102.0% of settling every candidate), at about half the cost.
  int settleShare = 40;
  int minSettles = 3;
  int maxSettles = 16;
  // An item whose first this many settles here all failed gives this region up: it tries
  // another (or another pick) instead. In a full room most settles went to items that then
  // failed all the same, each run to the step limit. On the shop at 1,000 (seed 1), at 12 half
  // the settles' steps went to tries that failed, a fifth of them to tries failing 12 settles,
  // where 96.5% of the tries that placed did so within their first 6; at 6: 4.1 settles an item,
  // not 5.0, all 1,000 placed, and Bullet moved 3, not 5; the room at 400 (seeds 1, 2) placed
  // 443, not 436.
  int failedSettlesBeforeGivingUp = 6;
  // The same on a fallback region, or where the item before found no pose. Measured on the
  // shared room (bench/room_bench.py, 200 asked): at 4, 188 placed with 11.7 settles an item,
  // against 168 with 13.6 at 12; 4 for the retries of a pick as well placed 167.
  int failedSettlesOnSecondChance = 4;
  // A pose closer than this many of the item's middle half extents to one whose settle failed, on
  // any face and yaw, is taken to fail alike: not settled, it counts as a failed settle. On the
  // shop at 1,000 (seed 1) half the settles after a failure lay near one, where it jammed among
  // its neighbours again. On the shared room at 150 (seeds 1-6, bench/room_bench.py) Bullet moved
  // 10, 3, 6 and 12 of about 890 items at 0, 0.25, 0.5 and 1 (books on books that slid, with what
  // they carried), at 5.8, 4.7, 4.3 and 3.8 settles an item. At 0.25 the shop at 1,000 takes 3.7
  // settles an item, not 4.4, 72 steps a settle, not 75, and 0.84 of the time.
  double failedNear = 0.25;
  // A screened search that has predicted no pose that stands (nothing it would settle) in this
  // share of its generations stops: the item has no place here. On the shop at 1,000 (seed 1;
  // measured on a build that also put woken items to sleep, since reverted),
  // 345 of 1,749 tries predicted none in all their generations, and 17 of the 1,000 that placed
  // first found one past half of theirs: at 0.5, 639 candidates an item, not 698, and 1,257
  // poses predicted, not 1,325; 999 placed, not 1,000, fitness 0.946 both (at 0.3: 604
  // candidates but 1,276 poses, the retries' searches).
  double stalledSearch = 0.5;
  int threads = 0;  // for the screening's predictions; 0: one per core
  double maxPenetration = 0.002;
  // The centre of mass this far inside the support (m), or less for a narrow item (see
  // kNarrowMargin in placement_rules.cpp).
  double minSupportMargin = 0.003;
  // Resting on clutter, at least this share of its base must lie over something (paper, not a
  // glass's rim): the judge calls under 20% perched.
  double minBaseSupport = 0.5;
  double maxPileHeight = 0.5;  // no pile grows taller over its region than this (m)
  // At least this share of the footprint over its region (paper 4.2's containment floor): a box
  // a third over a table's corner held in ODE and toppled in Bullet, and no one puts it there.
  double minContainment = 0.75;
  std::vector<Attractor> attractors;
};

struct Evaluation {
  PatternScores scores;
  double fitness = 0;
  bool acceptable = false;
  std::string problem;  // why not acceptable
};

}  // namespace clutter
