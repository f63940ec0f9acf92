#pragma once
// Clutter already in the scene that a job keeps where it is (a redo of some items): a library
// item at the world matrix placeClutter wrote for it, turned back into the body and rest pose
// that the physics world commits as placed clutter (JobSettings::fixed).
#include <array>
#include <string>
#include <utility>

#include "clutter/library.h"
#include "physics.h"

namespace clutter {

// `transform` is row-major, as PlacedRecord::transform: a rotation times a uniform scale (the
// item's world size over its library size), then the origin's translation. Throws InvalidInput
// naming `what` for an unknown item or another kind of matrix.
std::pair<Body, SettleResult> fixedClutter(const Library& library, const std::string& itemPath,
                                           const std::array<double, 16>& transform, const std::string& what);

}  // namespace clutter
