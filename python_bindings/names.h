#pragma once
// The Python spelling of each choice and pattern the module takes, one table each: the bindings
// parse keywords with them, name the defaults with them and list them (clutter_native.CHOICES,
// clutter_native.PATTERN_NAMES), so the add-on and the stubs never spell them again.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "clutter/analysis.h"
#include "clutter/errors.h"
#include "clutter/library.h"
#include "clutter/patterns.h"
#include "clutter/physics.h"
#include "clutter/weighting.h"

namespace clutter::bindings {

template <class Enum>
using Choice = std::pair<const char*, Enum>;

inline constexpr Choice<VisibilityUse> kVisibilityUses[] = {
    {"auto", VisibilityUse::Automatic}, {"dismiss", VisibilityUse::Dismiss}, {"weight", VisibilityUse::Weight}};
inline constexpr Choice<HemisphereMode> kHemispheres[] = {
    {"local", HemisphereMode::Local}, {"furniture", HemisphereMode::Furniture}, {"scene", HemisphereMode::Scene}};
inline constexpr Choice<CollisionShape> kCollisionShapes[] = {
    {"auto", CollisionShape::Auto}, {"box", CollisionShape::Box}, {"hull", CollisionShape::ConvexHull}};

// A class's facing_axis: ClassParams::facingAxis 0..5 in the item's frame.
inline constexpr const char* kFacingAxes[] = {"+x", "-x", "+y", "-y", "+z", "-z"};

// The eight patterns (paper 3.4) in the paper's order: a class's coefficient, its default and the
// score a placed item reports.
struct PatternField {
  const char* name;
  std::optional<double> ClassParams::Patterns::*coefficient;
  double PatternWeights::*weight;
  double PatternScores::*score;
};

inline constexpr PatternField kPatterns[] = {
    {"containment", &ClassParams::Patterns::containment, &PatternWeights::containment, &PatternScores::containment},
    {"positional", &ClassParams::Patterns::positional, &PatternWeights::positional, &PatternScores::positional},
    {"default_orientation", &ClassParams::Patterns::defaultOrientation, &PatternWeights::defaultOrientation,
     &PatternScores::defaultOrientation},
    {"orientation_conformity", &ClassParams::Patterns::orientationConformity, &PatternWeights::orientationConformity,
     &PatternScores::orientationConformity},
    {"boundary_alignment", &ClassParams::Patterns::boundaryAlignment, &PatternWeights::boundaryAlignment,
     &PatternScores::boundaryAlignment},
    {"disruption", &ClassParams::Patterns::disruption, &PatternWeights::disruption, &PatternScores::disruption},
    {"attractor", &ClassParams::Patterns::attractor, &PatternWeights::attractor, &PatternScores::attractor},
    {"facing", &ClassParams::Patterns::facing, &PatternWeights::facing, &PatternScores::facing}};

template <class Enum, std::size_t N>
std::vector<std::string> choiceNames(const Choice<Enum> (&choices)[N]) {
  std::vector<std::string> out;
  for (const auto& c : choices) out.emplace_back(c.first);
  return out;
}

// "'a', 'b' or 'c'", for error messages.
template <class Enum, std::size_t N>
std::string choiceList(const Choice<Enum> (&choices)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i)
    out += std::string(i == 0 ? "" : i + 1 == N ? " or " : ", ") + "'" + choices[i].first + "'";
  return out;
}

// The value named `name`; InvalidInput "<what> must be 'a', 'b' or 'c', got '<name>'" otherwise.
template <class Enum, std::size_t N>
Enum parseChoice(const Choice<Enum> (&choices)[N], const std::string& name, const std::string& what) {
  for (const auto& c : choices)
    if (name == c.first) return c.second;
  throw InvalidInput(what + " must be " + choiceList(choices) + ", got '" + name + "'");
}

template <class Enum, std::size_t N>
const char* nameOf(const Choice<Enum> (&choices)[N], Enum value) {
  for (const auto& c : choices)
    if (c.second == value) return c.first;
  throw Error("a choice without a name");  // a table above misses a value of its enum
}

}  // namespace clutter::bindings
