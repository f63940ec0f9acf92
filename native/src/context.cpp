#include "clutter/context.h"

#include "clutter/errors.h"

namespace clutter {

void Context::checkCancelled() const {
  if (cancelled()) throw Cancelled();
}

}  // namespace clutter
