#pragma once
// printf-style formatting of two numbers into a drop reason or a message.
#include <cstdio>
#include <string>

namespace clutter::detail {

inline std::string format(const char* pattern, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace clutter::detail
