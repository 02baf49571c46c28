// What a long computation calls between its steps so that the caller can do urgent work
// meanwhile: on the Mega, the control cycles that fall due while a motion is checked (the
// HAL's run_due_cycles(), controller/hal.hpp). Any callable taking nothing; NoYield does
// nothing and is the default everywhere.
#pragma once

namespace tendril {

struct NoYield {
  void operator()() const {}
};

}  // namespace tendril
