#pragma once
// Items chosen for one region, grouped into batches of related clutter (paper 4.2.1).
#include <cstdint>
#include <functional>
#include <vector>

#include "clutter/library.h"
#include "clutter/placement_types.h"
#include "clutter/tags.h"

namespace clutter {

struct Draw {
  int item = -1;       // library item node
  int classNode = -1;  // the composition class it was drawn from (for a retry with another pick)
  int batch = 0;       // batch number within the region, from 0
};

// Draws `count` items for a region. The first item of a batch comes from a composition class
// picked by weight; each later item, with the previous item's batch likelihood, joins its batch,
// else it starts a new batch. A batch's next item is drawn from the previous item's own class (its
// parent) where that class piles (holds an item that carries others), else from the composition
// class.
// Every Draw keeps its composition class. Items `eligible` rejects (too tall for the clearance,
// say) are never drawn; a class with none left is skipped.
std::vector<Draw> drawItems(const ResolvedComposition& composition, const Library& library, std::size_t count,
                            Random& random, const std::function<bool(int)>& eligible);

// The class a batch's next item comes from after `previous`, drawn from composition class
// `classNode`: the previous item's own class (its parent) where that class piles, else the
// composition class; an item that is its own composition class, itself.
int batchKind(const Library& library, int previous, int classNode);

// Whether `item` carries others on any of its faces.
bool carriesOnAnyFace(const Library& library, int item);
// Whether class `node` holds an item that carries others: a kind that piles.
bool piles(const Library& library, int node);

// Reorders each batch (a run of draws of one batch number) so that its items that carry others
// come first, in their drawn order, and the rest after them in theirs: placed in that order, the
// rest may go on them.
void carriersFirst(std::vector<Draw>& draws, const Library& library);

// As drawItems, but draws until the bounding-box volumes reach `volume` (the last item may pass it).
std::vector<Draw> drawItemsByVolume(const ResolvedComposition& composition, const Library& library, double volume,
                                    Random& random, const std::function<bool(int)>& eligible);

// The processing budget between [minimum, maximum] from a batch's neatness O_N = mean(C_N) * F_N.
Budget budgetFor(double neatness, const Budget& minimum, const Budget& maximum);

}  // namespace clutter
