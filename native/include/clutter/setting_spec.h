#pragma once
// The schema of a settings struct: per setting its Python name, kind, bounds, unit, label, help and
// choices, and how to read and write it. The module publishes it (clutter_native.settings_schema),
// reads its keywords by it and checks ranges with settingProblems, so a setting is written once:
// its struct member and its entry (analysisSchema in analysis.h, jobSchema in clutter.h).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace clutter {

enum class SettingKind {
  Real,
  Whole,   // a whole number within the bounds
  Flag,    // true or false
  Choice,  // one of `choices`, held as its index
  Range,   // a (minimum, maximum) pair of whole numbers within the bounds, minimum <= maximum
};

struct SettingChoice {
  const char* name;   // the Python spelling
  int value;          // its enum's value
  std::string label;  // the panel's
  std::string help;
};

template <class Settings>
struct SettingSpec {
  const char* name;
  SettingKind kind;
  const char* unit;  // "length", "area" (scene units at scene_scale 1), "degrees", "count" or "" (none)
  double min, max;   // the bounds; an open one is excluded
  bool minOpen, maxOpen;
  const char* section;                 // where the add-on offers it: "run", "surfaces" or "placement"; "" for nowhere
  const char* label;                   // the panel's: the name, short enough for the sidebar
  std::string help;                    // what it does and in which unit: the panel's tooltip and the CLI's --help
  std::vector<SettingChoice> choices;  // a Choice's, in its enum's order
  // Part 0 of the value (part 1: a Range's maximum), as a double: every value a setting takes is one
  // exactly (whole numbers lie within 2**53).
  double (*get)(const Settings&, int part);
  void (*set)(Settings&, int part, double value);
};

// A member as a schema value and back: enums by their value, whole numbers exactly.
template <class T>
double settingValue(T v) {
  if constexpr (std::is_enum_v<T>)
    return static_cast<int>(v);
  else
    return static_cast<double>(v);
}

template <class T>
void assignSetting(T& member, double v) {
  if constexpr (std::is_floating_point_v<T>)
    member = v;
  else
    member = static_cast<T>(static_cast<long long>(v));
}

// The get and set of a SettingSpec whose value is the member `field` of Settings.
#define CLUTTER_SETTING_FIELD(Settings, field)                             \
  [](const Settings& s, int) { return ::clutter::settingValue(s.field); }, \
      [](Settings& s, int, double v) { ::clutter::assignSetting(s.field, v); }

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// The shortest text that reads back as `v` (90, 0.1, 1e-06, 2147483647), as Python's repr writes it.
inline std::string formatReal(double v) {
  char buffer[32];
  if (v == std::floor(v) && std::fabs(v) < 1e16) {
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
    return buffer;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

// "must lie in (0, 90)", "must be finite and >= 0": what the bounds of `spec` ask.
template <class Settings>
std::string boundsText(const SettingSpec<Settings>& spec) {
  if (spec.max == kUnbounded)
    return std::string("must be finite and ") + (spec.minOpen ? "> " : ">= ") + formatReal(spec.min);
  return std::string("must lie in ") + (spec.minOpen ? "(" : "[") + formatReal(spec.min) + ", " + formatReal(spec.max) +
         (spec.maxOpen ? ")" : "]");
}

template <class Settings>
bool withinBounds(const SettingSpec<Settings>& spec, double v) {
  return std::isfinite(v) && (spec.minOpen ? v > spec.min : v >= spec.min) &&
         (spec.maxOpen ? v < spec.max : v <= spec.max);
}

// What is wrong with the settings `s` by `schema`, one message naming the setting per problem.
template <class Settings>
std::vector<std::string> settingProblems(const std::vector<SettingSpec<Settings>>& schema, const Settings& s) {
  std::vector<std::string> problems;
  for (const SettingSpec<Settings>& spec : schema) {
    const int parts = spec.kind == SettingKind::Range ? 2 : 1;
    for (int part = 0; part < parts; ++part) {
      const double v = spec.get(s, part);
      if (spec.kind == SettingKind::Choice || spec.kind == SettingKind::Flag || withinBounds(spec, v)) continue;
      problems.push_back(std::string(spec.name) + " " + boundsText(spec) + ", got " + formatReal(v));
    }
    if (spec.kind == SettingKind::Range && spec.get(s, 0) > spec.get(s, 1))
      problems.push_back(std::string(spec.name) + " must have minimum <= maximum, got (" + formatReal(spec.get(s, 0)) +
                         ", " + formatReal(spec.get(s, 1)) + ")");
  }
  return problems;
}

}  // namespace clutter
