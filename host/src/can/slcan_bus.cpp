// SlcanBus: the opening handshake, frame lines out, lines in (slcan_bus.hpp).
#include "tendril/can/slcan_bus.hpp"

#include <algorithm>
#include <utility>

#include "tendril/link/link_error.hpp"
#include "tendril/link/serial_port.hpp"

namespace tendril::can {
namespace {

using Clock = std::chrono::steady_clock;
using slcan::LineSplitter;

// The Sn command of `bitrate`; BusError naming the bus when SLCAN has none.
std::string set_rate_command(const std::string& name, std::uint32_t bitrate) {
  std::string c = slcan::bitrate_command(bitrate);
  if (c.empty()) {
    throw BusError(name + ": " + std::to_string(bitrate) +
                   " bit/s is not an SLCAN bit rate (S0..S8: " + slcan::bitrate_list() + ")");
  }
  return c;
}

// "S8" for messages: the command without its CR.
std::string shown(std::string_view command) {
  return slcan::printable(command.substr(0, command.size() - 1));
}

}  // namespace

SlcanBus::SlcanBus(std::unique_ptr<link::ByteStream> stream, std::uint32_t bitrate,
                   const SlcanOptions& options)
    : stream_(std::move(stream)), bitrate_(bitrate), options_(options) {
  name_ = "slcan " + stream_->name();
  const std::string set_rate = set_rate_command(name_, bitrate);
  // Whatever an earlier program left in the input is not an answer to us.
  try {
    char junk[256];
    while (stream_->read(junk, sizeof junk, Microseconds(0)) > 0) {
    }
  } catch (const link::LinkError& e) {
    stream_failed(e, "opening");
  }
  command(slcan::k_close, "close the channel");  // BELL: it was closed already
  if (!command(set_rate, "set the bit rate")) {
    throw BusError(name_ + ": the adapter refused \"" + shown(set_rate) + "\" (set the bit rate to " +
                   std::to_string(bitrate) + " bit/s) with BELL");
  }
  command(slcan::k_timestamps_off, "turn timestamps off");  // BELL: it has none
  if (!command(slcan::k_open, "open the channel")) {
    throw BusError(name_ + ": the adapter refused \"O\" (open the channel) with BELL");
  }
}

std::unique_ptr<SlcanBus> SlcanBus::open(const std::string& path, std::uint32_t bitrate,
                                         const SlcanOptions& options) {
  set_rate_command("slcan " + path, bitrate);  // before the port is touched
  std::unique_ptr<link::ByteStream> port;
  try {
    link::SerialOptions serial;
    serial.baud = options.serial_baud;
    port = std::make_unique<link::SerialPort>(path, serial);
  } catch (const link::LinkError& e) {
    throw BusError("slcan " + path + ": " + e.what());
  }
  return std::make_unique<SlcanBus>(std::move(port), bitrate, options);
}

SlcanBus::~SlcanBus() {
  try {
    if (stream_ && stream_->is_open()) stream_->try_write(slcan::k_close.data(), slcan::k_close.size());
  } catch (...) {
    // The adapter is gone: nothing to close.
  }
}

void SlcanBus::stream_failed(const std::exception& e, const char* during) const {
  throw BusError(name_ + ": the adapter's stream failed while " + during + ": " + e.what());
}

LineSplitter::Event SlcanBus::next_line(Clock::time_point deadline) {
  for (;;) {
    while (rx_pos_ < rx_end_) {
      const LineSplitter::Event e = splitter_.push(rx_[rx_pos_++]);
      if (e != LineSplitter::Event::None) return e;
    }
    const Clock::time_point now = Clock::now();
    const auto left = std::max(Clock::duration::zero(), deadline - now);
    std::size_t n = 0;
    try {
      n = stream_->read(rx_.data(), rx_.size(), std::chrono::duration_cast<link::Nanoseconds>(left));
    } catch (const link::LinkError& e) {
      stream_failed(e, "reading");
    }
    rx_pos_ = 0;
    rx_end_ = n;
    if (n == 0 && Clock::now() >= deadline) return LineSplitter::Event::None;
  }
}

bool SlcanBus::command(std::string_view command, const char* what) {
  try {
    stream_->write(command, std::chrono::duration_cast<link::Nanoseconds>(options_.reply_timeout));
  } catch (const link::LinkError& e) {
    stream_failed(e, (std::string("sending \"") + shown(command) + "\"").c_str());
  }
  const Clock::time_point deadline = Clock::now() + options_.reply_timeout;
  std::string seen;  // what came instead of an answer, for the message
  for (;;) {
    const LineSplitter::Event e = next_line(deadline);
    if (e == LineSplitter::Event::None) break;
    if (e == LineSplitter::Event::Truncated || splitter_.ended_by_bell()) return false;
    if (e != LineSplitter::Event::Line) continue;
    const slcan::Decoded d = slcan::decode(splitter_.line());
    if (d.kind == slcan::Kind::Ok) return true;
    if (d.kind == slcan::Kind::Error) return false;
    if (d.kind == slcan::Kind::Version) version_ = std::string(d.text);
    if (seen.size() < 80) {
      if (!seen.empty()) seen += ' ';
      seen += '"';
      seen += slcan::printable(splitter_.line());
      seen += '"';
    }
  }
  throw BusError(name_ + ": no answer to \"" + shown(command) + "\" (" + what + ") within " +
                 std::to_string(options_.reply_timeout.count()) + " ms" +
                 (seen.empty() ? " (is an SLCAN adapter on this port?)" : ", only " + seen));
}

bool SlcanBus::send(const Frame& f) {
  slcan::Line line;
  if (!slcan::encode(f, line)) return false;
  try {
    const std::size_t n = stream_->try_write(line.text.data(), line.size);
    if (n == 0) return false;  // nothing written: the frame is lost, the stream is clean
    if (n < line.size) {
      stream_->write(line.text.data() + n, line.size - n,
                     std::chrono::duration_cast<link::Nanoseconds>(options_.finish_line_timeout));
    }
  } catch (const link::LinkError& e) {
    stream_failed(e, "sending a frame");
  }
  return true;
}

RxStatus SlcanBus::receive(Frame& out, Microseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    const LineSplitter::Event e = next_line(deadline);
    if (e == LineSplitter::Event::None) return RxStatus::Empty;
    if (splitter_.ended_by_bell()) ++refused_;
    if (e == LineSplitter::Event::TooLong || e == LineSplitter::Event::Truncated) {
      slcan::Decoded d;
      d.reason = e == LineSplitter::Event::TooLong ? slcan::Reason::TooLong
                                                   : slcan::Reason::Truncated;
      malformed_ = '"' + slcan::printable(splitter_.line()) +
                   (e == LineSplitter::Event::TooLong ? "...\": " : "\": ") +
                   slcan::reason_text(splitter_.line(), d);
      return RxStatus::Malformed;
    }
    const slcan::Decoded d = slcan::decode(splitter_.line());
    switch (d.kind) {
      case slcan::Kind::Frame:
        out = d.frame;
        return RxStatus::Frame;
      case slcan::Kind::Ok:
      case slcan::Kind::TransmitAck:
        ++acks_;
        break;
      case slcan::Kind::Error:
        break;  // counted above
      case slcan::Kind::Version:
        version_ = std::string(d.text);
        break;
      case slcan::Kind::StatusFlags:
        flags_ = d.flags;
        break;
      case slcan::Kind::Malformed:
        malformed_ = '"' + slcan::printable(splitter_.line()) +
                     "\": " + slcan::reason_text(splitter_.line(), d);
        return RxStatus::Malformed;
    }
  }
}

}  // namespace tendril::can
