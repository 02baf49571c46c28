// The simulated Mega's serial port as a byte stream (mega_arm_stream.hpp).
#include "tendril/hil/mega_arm_stream.hpp"

#include <algorithm>

#include "tendril/link/link_error.hpp"

namespace tendril::hil {

void MegaArmStream::check_open() const {
  if (!open_) throw link::LinkError(link::LinkError::Kind::HungUp, name_ + ": stream closed");
}

void MegaArmStream::write_all(const void* data, std::size_t n, link::Nanoseconds) {
  write_some(data, n);
}

std::size_t MegaArmStream::write_some(const void* data, std::size_t n) {
  check_open();
  arm_.feed(static_cast<const char*>(data), n, arm_.now_us());
  return n;
}

std::size_t MegaArmStream::read_some(void* buf, std::size_t cap, link::Nanoseconds timeout) {
  check_open();
  const u64 wait_us = timeout.count() > 0 ? static_cast<u64>(timeout.count()) / 1000u : 0u;
  const u64 deadline_us = arm_.now_us() + wait_us;
  while (!arm_.has_output() && arm_.now_us() < deadline_us) {
    arm_.advance_to_us(std::min(arm_.now_us() + 1000, deadline_us));
  }
  return arm_.drain(static_cast<char*>(buf), cap);
}

}  // namespace tendril::hil
