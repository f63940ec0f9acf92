#pragma once
// What an item's mesh says about how it rests and what it carries, measured once per item: the
// collider that follows it (a box where it fills its box, ODE's cylinder where it is round, its
// convex hull otherwise), which of its sides are real flat faces that can carry other items,
// and its volume centre, where its mass is.
#include <array>
#include <vector>

#include "clutter/geometry.h"
#include "clutter/mesh.h"

namespace clutter {

enum class ColliderKind { Box, Cylinder, Hull };

// Measured on the shared models (../shared/assets), hull volume over box volume: books, pads
// and storage boxes 0.98-1.00 are boxes; a ring binder 0.91 (its round spine), a letter rack
// 0.91 and a tray 0.90 stand on less than their boxes' bases, and a binder standing on its box
// fell over in Bullet. Round items, hull volume over the cylinder round their axis: a tumbler
// 0.95, a jar 0.92, a can 0.87; a wine bottle 0.78 and a pencil 0.70 (its hexagon and point).
constexpr double kBoxFill = 0.95;
constexpr double kCylinderFill = 0.85;
constexpr double kRoundness = 0.95;  // the two extents across a round axis agree this well
// A round item may lie on its side along a line only when it is long: a disc on its rim (a
// bowl, a plate) rolls away at the slightest push.
constexpr double kLyingLength = 1.5;  // its length over its diameter
// A side carries other items when a flat face covers this share of its footprint there, so does
// the side it stands on (an upturned glass's foot is flat, but it stands on a rim), and it stands
// no taller than it is wide (a tray on its edge has a flat rim, and whatever it carries topples it).
constexpr double kCarryCover = 0.5;
// The share of an item's extent, from its base up, whose mesh vertices ShapeFacts keeps as its
// base's (a settled item's tilt lifts some of them), and at most this many, evenly taken.
constexpr double kBaseVertexBand = 0.1;
constexpr std::size_t kMaxBaseVertices = 256;

struct Collider {
  ColliderKind kind = ColliderKind::Box;
  int axis = 2;         // a round item's axis in the item's frame (0 X, 1 Y, 2 Z)
  double radius = 0;    // and its radius: the cylinder's, for a cylinder collider
  bool mayLie = false;  // long and round: resting on a line along its axis is resting
  Vec3 massCentre;      // the volume centre, relative to the bounding box's centre
};

// Hull corners this near the lowest (m) are an item's base on a level: for FaceRest here, and for
// the placement rules' margin of a settled item.
constexpr double kRestBand = 0.001;

// How an item rests on a level when put down on a die face (see dieFaceRotation): rolled, as if
// slowly, to where its centre of mass lies lowest, as a hull corner or a rim would tip it.
// Lengths in the item's units.
struct FaceRest {
  double tilt = 0;    // how far it turned from the die face to that rest (radians)
  double inside = 0;  // how far its centre of mass lies inside its base there
  double lying = 0;   // a long round item's centre inside its line of support, along its axis
  double height = 0;  // its centre of mass over its base
};

struct ShapeFacts {
  Collider collider;
  std::array<FaceRest, 6> rests;  // per die face up, on its hull (else its box)
  double hullFill = 1;            // hull volume over box volume (1 without a hull)
  // Per die face (see dieFaceRotation: 0 +Z up, 1 -Z, 2 +X, 3 -X, 4 +Y, 5 -Y), the share of the
  // footprint that a flat face of the mesh covers at the top.
  std::array<double, 6> topCover{1, 1, 1, 1, 1, 1};
  std::array<bool, 6> carries{true, true, true, true, true, true};  // per die face, by the above
  // Per die face up, the mesh's vertices in the lowest kBaseVertexBand of the item (none without a
  // mesh): where the judge, which measures from vertices, finds it touching what it rests on.
  std::array<std::vector<Vec3>, 6> baseVertices;
};

// `hull` and the mesh's vertices are in the item's frame about its bounding box's centre;
// `size` is the box. Without a hull the item is a box; without a mesh its sides are judged by
// its hull's faces.
ShapeFacts measureShape(const Vec3& size, const std::vector<Vec3>& hull, const std::vector<Vec3>& meshVertices,
                        const std::vector<Triangle>& meshTriangles);

// The die face whose side points most nearly up under `rotation` applied to the item's frame.
int faceUp(const Vec3& localUp);

}  // namespace clutter
