#pragma once
// One object of the scene as the caller gives it: the analysis finds regions on it, the physics
// makes a static collider of it.
#include <string>

#include "clutter/mesh.h"

namespace clutter {

struct SceneObject {
  std::string name;
  PolygonMesh mesh;
  double attraction = 1.0;  // 0: an obstacle, never a region; its tag's F_A multiplies it
};

}  // namespace clutter
