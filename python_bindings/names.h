#pragma once
// The Python spelling of the class parameters' facing axes and of the patterns, one table each
// (the settings' choices are their schemas'): the bindings parse with them and list them
// (clutter_native.CHOICES, clutter_native.PATTERN_NAMES), so the add-on never spells them again.
#include <optional>

#include "clutter/library.h"
#include "clutter/patterns.h"

namespace clutter::bindings {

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

}  // namespace clutter::bindings
