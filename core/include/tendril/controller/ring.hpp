// A fixed-capacity FIFO of plain values: the motion queue and the event queue.
//
// Storage is an array inside the object (no heap); push fails when full, pop when empty.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace controller {

template <typename E, usize N>
class Ring {
 public:
  static constexpr usize capacity() { return N; }
  usize size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == N; }

  // Appends e; false (and nothing changed) when full.
  bool push(const E& e) {
    if (full()) return false;
    items_[(head_ + count_) % N] = e;
    ++count_;
    return true;
  }

  // Appends e, dropping the oldest element when full.
  void push_overwrite(const E& e) {
    if (full()) pop_discard();
    push(e);
  }

  // Removes the oldest element into e; false when empty.
  bool pop(E& e) {
    if (empty()) return false;
    e = items_[head_];
    pop_discard();
    return true;
  }

  // The oldest element (the queue must not be empty).
  const E& front() const { return items_[head_]; }

  void clear() {
    head_ = 0;
    count_ = 0;
  }

 private:
  void pop_discard() {
    head_ = static_cast<u8>((head_ + 1) % N);
    --count_;
  }

  E items_[N];
  u8 head_ = 0;
  u8 count_ = 0;
};

}  // namespace controller
}  // namespace tendril
