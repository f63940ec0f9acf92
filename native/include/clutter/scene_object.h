#pragma once
// One object of the scene as the caller gives it, and its mesh: the analysis finds regions on it,
// the physics makes a static collider of it. What the core computes on a mesh is mesh.h's.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "clutter/geometry.h"

namespace clutter {

using Index = std::uint32_t;
using Triangle = std::array<Index, 3>;
constexpr Index kNoIndex = 0xFFFFFFFFu;
// Ray tracing runs in single precision; coordinates past this lose all meaning there.
constexpr double kMaxCoordinate = 1e12;

// Polygons as Blender stores them: polygon p uses loops[loopStart[p] .. loopStart[p]+loopTotal[p]).
struct PolygonMesh {
  std::vector<Vec3> vertices;
  std::vector<Index> loopStart;
  std::vector<Index> loopTotal;
  std::vector<Index> loops;
  std::vector<Triangle> triangles;  // for ray tracing; empty means "triangulate the polygons"

  std::size_t polygonCount() const { return loopStart.size(); }
  Index corner(std::size_t polygon, Index i) const { return loops[loopStart[polygon] + i]; }
  // Throws InvalidInput naming `name` and the field at fault.
  void validate(const std::string& name) const;
  Bounds bounds() const;
};

struct SceneObject {
  std::string name;
  PolygonMesh mesh;
  double attraction = 1.0;  // 0: an obstacle, never a region; its tag's F_A multiplies it
};

}  // namespace clutter
