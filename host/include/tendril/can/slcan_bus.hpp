// A CAN bus through an SLCAN (Lawicel) adapter on a byte stream: a CAN-USB stick that shows up
// as a serial port (/dev/ttyACM0, /dev/ttyUSB0), or a pseudo-terminal in tests.
//
// Opening sends, and checks the reply to each (CR = OK, BELL = refused, silence = no adapter):
//   C    close the channel, in case a previous program left it open (a BELL is accepted here:
//        an adapter whose channel is already closed refuses C)
//   Sn   the bit rate (S8 = 1 Mbit/s; slcan_codec.hpp lists S0..S8)
//   Z0   receive timestamps off (a BELL is accepted: an adapter without timestamps has them off)
//   O    open the channel
// A refused or unanswered Sn or O, or no reply to C, throws BusError naming the port, the
// command and what came back. The destructor sends C.
//
// send() writes the frame's line without waiting: false when the stream has no room for it
// (the adapter's USB link is stalled) or the frame cannot be encoded. The adapter answers a
// queued frame with "z" / "Z" (or nothing) and a refused one with BELL; receive() consumes those
// replies and counts the BELLs in refused_after_send().
// receive() cuts the stream into lines and returns the first frame, or Malformed with
// malformed_text() = the line, printable, and why: `"t12G1AA": bad hex digit "G" at column 3`.
// A stream that fails (the adapter unplugged) throws BusError naming the port.
//
// The wait in receive() is on the stream (the wall clock): this is a real transport.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "tendril/can/bus.hpp"
#include "tendril/can/slcan_codec.hpp"
#include "tendril/link/byte_stream.hpp"

namespace tendril::can {

struct SlcanOptions {
  // How long the adapter may take to answer each opening command.
  std::chrono::milliseconds reply_timeout{500};
  // How long send() may wait to finish a line the stream took only part of. A line is never
  // left half-written: the adapter would read the next command as part of it.
  std::chrono::milliseconds finish_line_timeout{20};
  // Line speed of the serial port for open(); a USB adapter (CDC ACM) ignores it.
  int serial_baud = 115200;
};

class SlcanBus final : public Bus {
 public:
  // Opens the adapter on `stream` at `bitrate` bit/s (one of S0..S8). BusError when the bit rate
  // has no S code or the adapter refuses or does not answer.
  SlcanBus(std::unique_ptr<link::ByteStream> stream, std::uint32_t bitrate,
           const SlcanOptions& options = {});
  // Opens the serial port `path` and the adapter on it. BusError naming the path when the port
  // cannot be opened (missing, in use, no permission).
  static std::unique_ptr<SlcanBus> open(const std::string& path, std::uint32_t bitrate,
                                        const SlcanOptions& options = {});
  // Closes the channel (C), ignoring a stream that has gone.
  ~SlcanBus() override;

  bool send(const Frame& f) override;
  RxStatus receive(Frame& out, Microseconds timeout) override;
  const std::string& malformed_text() const override { return malformed_; }
  const std::string& name() const override { return name_; }
  std::uint32_t bitrate() const override { return bitrate_; }
  std::uint64_t refused_after_send() const override { return refused_; }

  // Replies consumed by receive(): "z"/"Z" and lone CRs, and the last version and status flags
  // an adapter volunteered (or was asked for by a caller writing V / F itself).
  std::uint64_t acks() const { return acks_; }
  const std::string& version() const { return version_; }
  std::uint8_t last_status_flags() const { return flags_; }

 private:
  // Sends `command` (with its CR) and waits for CR or BELL. Returns true for CR, false for BELL;
  // BusError on silence. Frame lines and other replies that arrive meanwhile are skipped.
  bool command(std::string_view command, const char* what);
  // The next event of the line splitter from bytes already read or read within `deadline`.
  slcan::LineSplitter::Event next_line(std::chrono::steady_clock::time_point deadline);
  // Wraps a stream failure as BusError naming the port.
  [[noreturn]] void stream_failed(const std::exception& e, const char* during) const;

  std::unique_ptr<link::ByteStream> stream_;
  std::uint32_t bitrate_;
  SlcanOptions options_;
  std::string name_;
  std::string malformed_;
  std::string version_;
  std::uint8_t flags_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t acks_ = 0;
  slcan::LineSplitter splitter_;
  std::array<char, 256> rx_{};
  std::size_t rx_pos_ = 0;
  std::size_t rx_end_ = 0;
};

}  // namespace tendril::can
