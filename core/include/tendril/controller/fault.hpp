// A controller fault: a result code and the detail that names the joint, axis or servo, the
// value and the limit (protocol units). Every monitor returns one; the controller latches the
// first into its alarm. Shared by the worm-arm and LingXtend controllers.
#pragma once

#include "tendril/port/types.hpp"
#include "tendril/protocol/messages.hpp"
#include "tendril/status.hpp"

namespace tendril {
namespace controller {

template <typename T>
struct Fault {
  Status status;  // Ok: nothing to report
  protocol::Detail<T> detail;

  bool raised() const { return status != Status::Ok; }
};

template <typename T>
constexpr Fault<T> no_fault() {
  return Fault<T>{Status::Ok, protocol::Detail<T>{0, 0, 0}};
}

template <typename T>
constexpr Fault<T> make_fault(Status s, i8 index, T value, T limit) {
  return Fault<T>{s, protocol::Detail<T>{index, value, limit}};
}

}  // namespace controller
}  // namespace tendril
