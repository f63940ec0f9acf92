#include "clutter/pose.h"

#include <string>

#include "clutter/errors.h"

namespace clutter {

Quat dieFaceRotation(int face) {
  // Each turn carries the named local axis onto world +Z; a 180-degree turn about X flips -Z up.
  switch (face) {
    case 0:
      return Quat{};
    case 1:
      return Quat::fromAxisAngle({1, 0, 0}, M_PI);
    case 2:
      return Quat::fromAxisAngle({0, 1, 0}, -M_PI / 2);
    case 3:
      return Quat::fromAxisAngle({0, 1, 0}, M_PI / 2);
    case 4:
      return Quat::fromAxisAngle({1, 0, 0}, M_PI / 2);
    case 5:
      return Quat::fromAxisAngle({1, 0, 0}, -M_PI / 2);
    default:
      throw InvalidInput("die face " + std::to_string(face) + " is out of range; faces are 0..5");
  }
}

}  // namespace clutter
