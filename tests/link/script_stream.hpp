// A ByteStream double for unit tests: reads return prepared chunks one by one, writes are
// recorded, and a hook can answer each write (a scripted controller without a thread).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <functional>
#include <string>
#include <thread>

#include "tendril/link/byte_stream.hpp"

namespace tendril::link::test {

class ScriptStream : public ByteStream {
 public:
  // Called with each block written, to queue the answer with add().
  std::function<void(const std::string&)> on_write;
  std::string written;            // every byte written, in order
  std::size_t accept = SIZE_MAX;  // bytes try_write takes in all (to model a full line)
  bool peer = true;               // what connected() reports
  int reads = 0;                  // read() calls

  // Queues a chunk for one read() (a read returns at most one chunk).
  void add(std::string chunk) { chunks_.push_back(std::move(chunk)); }
  std::size_t unread_chunks() const { return chunks_.size(); }

  bool connected() override { return open_ && peer; }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  const std::string& name() const override { return name_; }

 private:
  void write_all(const void* data, std::size_t n, Nanoseconds) override {
    const std::string block(static_cast<const char*>(data), n);
    written += block;
    if (on_write) on_write(block);
  }
  std::size_t write_some(const void* data, std::size_t n) override {
    const std::size_t k = std::min(n, accept);
    accept -= k;
    written.append(static_cast<const char*>(data), k);
    return k;
  }
  std::size_t read_some(void* buf, std::size_t cap, Nanoseconds timeout) override {
    ++reads;
    if (chunks_.empty()) {
      // Nothing scripted: wait a little of the timeout rather than spin.
      std::this_thread::sleep_for(std::min<Nanoseconds>(timeout, std::chrono::milliseconds(1)));
      return 0;
    }
    std::string& front = chunks_.front();
    const std::size_t n = std::min(cap, front.size());
    std::memcpy(buf, front.data(), n);
    front.erase(0, n);
    if (front.empty()) chunks_.pop_front();
    return n;
  }

  std::deque<std::string> chunks_;
  bool open_ = true;
  std::string name_ = "script";
};

}  // namespace tendril::link::test
