#pragma once
// The one error hierarchy of the core. The bindings map InvalidInput to ValueError and
// Cancelled to clutter_native.Cancelled; everything else is a plain Error.
#include <stdexcept>
#include <string>

namespace clutter {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InvalidInput : public Error {
 public:
  using Error::Error;
};

class Cancelled : public Error {
 public:
  Cancelled() : Error("the operation was cancelled") {}
};

}  // namespace clutter
