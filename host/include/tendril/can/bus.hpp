// A CAN bus as the host sees it: frames out, frames in, whatever carries them.
//
// The servo-bus master (servo_bus_master.hpp) is written against this interface alone, so the
// same master drives a CAN-USB adapter speaking SLCAN on a serial port (slcan_bus.hpp), a Linux
// SocketCAN interface (socketcan_bus.hpp) and the simulated LingXtend bus (sim/lingxtend).
//
// send() never blocks for long: a transport queues the frame or reports that it could not.
// receive() hands over one frame, or tells that the transport received something that is not
// a frame (a garbled SLCAN line, a truncated SocketCAN read): the master treats that as a bus
// fault, it never guesses at the content. A transport that cannot go on at all (the adapter
// unplugged, the interface down) throws BusError naming the device.
//
// Time: `timeout` is how long receive() may wait for a frame. A real transport waits on the
// wall clock; the simulated bus lets simulated time pass instead (see its header). Neither
// reads the controller's clock.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "tendril/canopen/frame.hpp"

namespace tendril::can {

using canopen::Frame;
using Microseconds = std::chrono::microseconds;

// A transport that cannot go on; what() names the device and the cause.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one receive() produced.
enum class RxStatus : std::uint8_t {
  Empty,      // nothing arrived within the timeout
  Frame,      // `out` holds a frame
  Malformed,  // input that is not a frame; malformed_text() tells what it was
};

class Bus {
 public:
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  virtual ~Bus() = default;

  // Queues `f` for sending. False when the transport's transmit queue is full or the adapter
  // refused the frame: the frame is lost, and the caller decides (the master: bus overload).
  virtual bool send(const Frame& f) = 0;
  // One received frame, waiting up to `timeout` (zero: only what is already there).
  virtual RxStatus receive(Frame& out, Microseconds timeout) = 0;
  // After RxStatus::Malformed: the offending input, printable (for the error message).
  virtual const std::string& malformed_text() const = 0;
  // The bus's name for messages: "slcan /dev/ttyACM0", "socketcan can0", "simulated".
  virtual const std::string& name() const = 0;
  // The bit rate (bit/s) the bus runs at: the master checks that a cycle's frames fit.
  virtual std::uint32_t bitrate() const = 0;
  // Frames send() accepted that the transport refused later, since it was opened. An SLCAN
  // adapter answers each frame line after the fact, with BELL when its transmit queue is full
  // or the bus is off; receive() counts those. A rise means frames were lost, as a false send()
  // does. 0 for transports that know at send() time (SocketCAN, the simulated bus).
  virtual std::uint64_t refused_after_send() const { return 0; }
};

}  // namespace tendril::can
