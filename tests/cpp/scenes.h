#pragma once
// Scenario scenes of the paper's results (figures 7 and 8), and the plausibility checks every
// scenario test runs on its result.
#include <gtest/gtest.h>

#include <cmath>

#include "clutter/clutter.h"
#include "shapes.h"

namespace clutter::test {

// Figure 8: a desk of top 1.2 x 0.6 at 0.75, on four legs.
inline std::vector<SceneObject> deskScene() {
  PolygonMesh desk;
  addBox(desk, {0, 0, 0.72}, {1.2, 0.6, 0.75});
  for (double x : {0.0, 1.15})
    for (double y : {0.0, 0.55}) addBox(desk, {x, y, 0}, {x + 0.05, y + 0.05, 0.72});
  return {{"desk", desk, 1.0}};
}

// Hull points of a box with its corners cut off by a tenth of each side, in the local frame.
inline std::vector<Vec3> chamferedBox(const Vec3& size, const Vec3& centre) {
  std::vector<Vec3> points;
  for (int corner = 0; corner < 8; ++corner)
    for (int cut = 0; cut < 3; ++cut) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const double side = (corner >> k & 1) ? 0.5 : -0.5;
        const double inset = k == cut ? 0.4 : 0.5;
        (k == 0 ? p.x : k == 1 ? p.y : p.z) = side / 0.5 * inset * size[k];
      }
      points.push_back(centre + p);
    }
  return points;
}

// Desk clutter: books and papers that pile, and pens; with hull points when `hulls` is set.
inline Library deskLibrary(bool hulls = false) {
  auto shape = [&](Vec3 size, Vec3 centre) {
    return ItemShape{size, centre, hulls ? chamferedBox(size, centre) : std::vector<Vec3>{}};
  };
  Library lib;
  ClassParams books;
  books.batchLikelihood = 0.8;
  books.neatness = 0.6;
  books.patterns.positional = 1.0;
  books.patterns.orientationConformity = 0.6;
  const int b = lib.addClass(Library::kRoot, "books", books);
  lib.addItem(b, "novel", shape({0.15, 0.22, 0.03}, {0, 0, 0.015}));
  lib.addItem(b, "atlas", shape({0.25, 0.33, 0.04}, {0, 0, 0.02}));
  ClassParams papers;
  papers.batchLikelihood = 0.8;
  papers.patterns.positional = 1.0;
  papers.patterns.boundaryAlignment = 0.5;
  const int p = lib.addClass(Library::kRoot, "papers", papers);
  lib.addItem(p, "pad", shape({0.21, 0.297, 0.01}, {0, 0, 0.005}));
  const int pens = lib.addClass(Library::kRoot, "pens");
  lib.addItem(pens, "pen", shape({0.14, 0.012, 0.012}, {0, 0, 0}));
  return lib;
}

// Figure 7: a shelf board against a wall (behind it, at +y).
inline std::vector<SceneObject> shelfScene() {
  PolygonMesh shelf;
  addBox(shelf, {0, 0, 0.98}, {0.9, 0.3, 1.0});  // board, top at 1.0
  PolygonMesh wall;
  addBox(wall, {-0.5, 0.3, 0.0}, {1.4, 0.32, 2.0});
  return {{"shelf", shelf, 1.0}, {"wall", wall, 0.0}};
}

// Issue 24's figure 7: a 1.2 x 0.3 m board against a back wall (at +y) with a side wall at its +x
// end, in a room shell. The side wall is nearer to a book at that end than the back wall is.
inline std::vector<SceneObject> cornerShelfScene() {
  PolygonMesh room;
  addBox(room, {-2.5, -2.5, 0}, {2.5, 2.5, 2.7}, true);
  PolygonMesh shelf;
  addBox(shelf, {0, 2.2, 0.98}, {1.2, 2.5, 1.0});  // board, top at 1.0, back at the room's wall
  PolygonMesh walls;
  addBox(walls, {1.2, 2.2, 0.98}, {1.22, 2.5, 1.4});   // the side wall, at the board's +x end
  addBox(walls, {-0.2, 2.48, 1.0}, {1.22, 2.5, 1.4});  // a back board above the shelf
  return {{"room", room, 0.0}, {"shelf", shelf, 1.0}, {"walls", walls, 0.0}};
}

// Books modelled standing: x is the thickness, y the depth (spine at -y), z the height.
inline Library rowLibrary() {
  Library lib;
  ClassParams books;
  books.batchLikelihood = 1.0;
  books.neatness = 1.0;
  books.facingAxis = 3;  // -y: the spine
  books.patterns.containment = 1.0;
  books.patterns.positional = 1.0;
  books.patterns.defaultOrientation = 1.0;
  books.patterns.orientationConformity = 1.0;
  books.patterns.boundaryAlignment = 0.3;
  books.patterns.disruption = 1.0;
  books.patterns.attractor = 0.6;
  books.patterns.facing = 1.0;
  const int b = lib.addClass(Library::kRoot, "books", books);
  lib.addItem(b, "book", {{0.03, 0.2, 0.24}, {0, 0, 0.12}, {}});
  return lib;
}

// Room scenes (issue 8). The room is 5 x 5 x 2.7 m about the origin, floor at z = 0.

// Walls, floor and ceiling as one object of inward faces.
inline SceneObject roomShell() {
  PolygonMesh m;
  addBox(m, {-2.5, -2.5, 0}, {2.5, 2.5, 2.7}, true);
  return {"room", m, 1.0};
}

// The same room as separate slabs 10 cm thick: floor, four walls, ceiling.
inline std::vector<SceneObject> roomSlabs() {
  return {{"floor", box({-2.6, -2.6, -0.1}, {2.6, 2.6, 0}), 1.0},
          {"wall_n", box({-2.6, 2.5, 0}, {2.6, 2.6, 2.7}), 1.0},
          {"wall_s", box({-2.6, -2.6, 0}, {2.6, -2.5, 2.7}), 1.0},
          {"wall_e", box({2.5, -2.5, 0}, {2.6, 2.5, 2.7}), 1.0},
          {"wall_w", box({-2.6, -2.5, 0}, {-2.5, 2.5, 2.7}), 1.0},
          {"ceiling", box({-2.6, -2.6, 2.7}, {2.6, 2.6, 2.8}), 1.0}};
}

// An open bookcase (two posts 2 m tall, four boards, no back) with its back against the +y wall
// at `x`: boards 0.92 x 0.26 with tops at 0.33 / 0.60 / 0.87 / 1.14. The room is within 4 times
// its diagonal, which once made the room its furniture.
inline SceneObject bookcase(double x) {
  PolygonMesh m;
  const double back = 2.5, front = back - 0.3;
  addBox(m, {x, front, 0}, {x + 0.04, back, 2.0});
  addBox(m, {x + 0.96, front, 0}, {x + 1.0, back, 2.0});
  for (double top : {0.33, 0.60, 0.87, 1.14})
    addBox(m, {x + 0.04, front + 0.02, top - 0.026}, {x + 0.96, back - 0.02, top});
  return {"bookcase", m, 1.0};
}

// A closed cabinet on legs, front at y = y0: a carcass (with an inner shelf in its upper part,
// 0.84 m up) and, as separate objects, a door over the upper part and two drawers (bottoms at
// 0.21 and 0.42) below. `doorAttraction` 0 makes the door an obstacle, as outside the furniture.
inline std::vector<SceneObject> closedCabinet(double x0, double y0, double doorAttraction = 1.0) {
  const double w = 0.8, d = 0.45, t = 0.02;
  PolygonMesh carcass;
  for (double x : {x0, x0 + w - 0.04})
    for (double y : {y0, y0 + d - 0.04}) addBox(carcass, {x, y, 0}, {x + 0.04, y + 0.04, 0.15});
  addBox(carcass, {x0, y0, 0.15}, {x0 + t, y0 + d, 1.05});
  addBox(carcass, {x0 + w - t, y0, 0.15}, {x0 + w, y0 + d, 1.05});
  addBox(carcass, {x0, y0 + d - t, 0.15}, {x0 + w, y0 + d, 1.05});
  addBox(carcass, {x0, y0, 0.15}, {x0 + w, y0 + d, 0.17});
  addBox(carcass, {x0, y0, 1.03}, {x0 + w, y0 + d, 1.05});
  addBox(carcass, {x0 + t, y0 + t, 0.58}, {x0 + w - t, y0 + d - t, 0.6});   // between drawers and door
  addBox(carcass, {x0 + t, y0 + t, 0.82}, {x0 + w - t, y0 + d - t, 0.84});  // the shelf behind the door
  std::vector<SceneObject> out{{"cabinet", carcass, 1.0}};
  // Fronts overlap the carcass by 5 mm so that no ray slips between them.
  out.push_back({"cabinet_door", box({x0 + 0.015, y0, 0.595}, {x0 + w - 0.015, y0 + t, 1.035}), doorAttraction});
  for (int k = 0; k < 2; ++k) {
    const double z = 0.18 + 0.2 * k;
    PolygonMesh drawer;
    addBox(drawer, {x0 + 0.015, y0, z}, {x0 + w - 0.015, y0 + t, z + 0.2});                   // front
    addBox(drawer, {x0 + 0.03, y0 + t, z + 0.02}, {x0 + w - 0.03, y0 + d - 0.03, z + 0.03});  // bottom
    addBox(drawer, {x0 + 0.03, y0 + d - 0.04, z + 0.02}, {x0 + w - 0.03, y0 + d - 0.03, z + 0.15});
    addBox(drawer, {x0 + 0.03, y0 + t, z + 0.02}, {x0 + 0.04, y0 + d - 0.04, z + 0.15});
    addBox(drawer, {x0 + w - 0.04, y0 + t, z + 0.02}, {x0 + w - 0.03, y0 + d - 0.04, z + 0.15});
    out.push_back({"cabinet_drawer_" + std::to_string(k + 1), drawer, 1.0});
  }
  return out;
}

// A desk 1.2 x 0.6 at 0.75 whose legs are joined by a foot bar 3 cm above the floor.
inline SceneObject deskWithFootBar(double x0, double y0) {
  PolygonMesh m;
  addBox(m, {x0, y0, 0.72}, {x0 + 1.2, y0 + 0.6, 0.75});
  for (double x : {x0, x0 + 1.15})
    for (double y : {y0, y0 + 0.55}) addBox(m, {x, y, 0}, {x + 0.05, y + 0.05, 0.72});
  addBox(m, {x0 + 0.05, y0 + 0.25, 0.0}, {x0 + 1.15, y0 + 0.35, 0.03});
  return {"desk", m, 1.0};
}

// The furniture of the room scenes: a bookcase against the +y wall, a closed cabinet and a desk.
inline std::vector<SceneObject> roomFurniture() {
  std::vector<SceneObject> out{bookcase(-2.0)};
  for (SceneObject& o : closedCabinet(0.5, 1.0)) out.push_back(std::move(o));
  out.push_back(deskWithFootBar(-1.5, -1.5));
  return out;
}

inline Vec3 halfExtentsOf(const Library& lib, const PlacedRecord& r, double sceneScale = 1.0) {
  return lib.shape(r.item).size * (0.5 * sceneScale / lib.resolve(r.item).notionalScale);
}

}  // namespace clutter::test
