// A byte stream straight into a VirtualArm (in_process_stream.hpp).
#include "tendril/sim/in_process_stream.hpp"

#include "tendril/link/link_error.hpp"

namespace tendril::sim {

void InProcessStream::check_open() const {
  if (!open_) throw link::LinkError(link::LinkError::Kind::HungUp, name_ + ": stream closed");
}

void InProcessStream::write_all(const void* data, std::size_t n, link::Nanoseconds) {
  write_some(data, n);
}

std::size_t InProcessStream::write_some(const void* data, std::size_t n) {
  check_open();
  arm_.feed(static_cast<const char*>(data), n, arm_.now_us());
  return n;
}

std::size_t InProcessStream::read_some(void* buf, std::size_t cap, link::Nanoseconds timeout) {
  check_open();
  const u64 wait_us = timeout.count() > 0 ? static_cast<u64>(timeout.count()) / 1000u : 0u;
  const u64 deadline_us = arm_.now_us() + wait_us;
  // One control cycle at a time: output appears at cycle boundaries.
  while (!arm_.has_output() && arm_.now_us() < deadline_us) {
    const u64 next = arm_.next_cycle_us() > arm_.now_us() ? arm_.next_cycle_us() : arm_.now_us() + 1;
    arm_.advance_to(next < deadline_us ? next : deadline_us);
  }
  return arm_.drain(static_cast<char*>(buf), cap);
}

}  // namespace tendril::sim
