#pragma once
// Room shells: objects that bound the room rather than furnish it (a room object, a floor or
// ground plane, a ceiling, wall slabs). They occlude clearance rays but never hide a region from
// view, never join a region's furniture and carry no regions unless the floor is asked for.
#include <vector>

#include "clutter/geometry.h"

namespace clutter {

// Which of the objects (by their world bounds) are room shells. Every rule asks that MOST other
// objects lie inside the candidate and are at most half as wide and deep as it, since furniture
// parts (drawers, shelves, doors) span most of their carcass while a room's contents do not:
//  - enclosure: its bounds hold the others' centres (a single room object);
//  - floor: a thin slab (as a wall is) at the scene's lowest level, with the others standing on
//    or above its top, within its XY extent;
//  - ceiling: the same from above, over a recognised floor;
//  - wall: a thin slab from the floor up to the ceiling (or the scene's top), at least twice as
//    long as the median other object is wide (a carcass's side or back panel is not).
// Thin objects as long as the candidate along a side (walls, baseboards) count neither way. Then
// room trim: an object backed onto a wall's face or set into it, standing out of it at most 4% of
// the wall's height and a tenth of its own length or height, that runs along a quarter of the
// wall, is skirting (on the floor, at most a tenth of the wall tall), is set into the wall, or
// rises from the floor to a door's height (over 60% of the wall): baseboards, picture rails, door
// frames and doors, sills, windows. One inside a furniture object's bounds is a part of it.
// `tolerance` is the contact slack in scene units (feet sunk into a floor, gaps under a ceiling).
std::vector<bool> findRoomShells(const std::vector<Bounds>& objects, double tolerance);

}  // namespace clutter
