// The LingXtend servo bus as Tendril wires and configures it: which node is which axis, the
// process-data layout every drive is configured with, and the scaling of drive units.
//
// The drives speak CANopen with the CiA 402 drive profile (cia402.hpp). A real drive is set up
// to this layout over SDO at bring-up (the master writes the PDO mapping objects); the simulated
// drives start with it. docs/servo_bus.md is the user's reference.
//
// Cycle (one per sync period; the paper's arm control loop ran at 60 Hz):
//   master:  SYNC (COB-ID 0x080), then RPDO1 + RPDO2 to each drive
//   drives:  answer each SYNC with TPDO1 + TPDO2 (transmission type 1) and apply the targets
//            received since the last SYNC at the next one: every drive one sync period behind
//            the master, all six together. (RPDOs first, then SYNC, would not do this: an
//            adapter that sends its queue lowest identifier first puts SYNC 0x080 ahead of
//            all but node 1's RPDO1.)
// These 25 frames take 2.47 ms of a 1 Mbit/s bus, 3.00 ms at worst with stuff bits
// (bit_time.hpp), so the bus cannot exchange them at 1 kHz: it runs at a sync period that keeps
// it under 70 % load, 5 ms (200 Hz). The controller loop may run faster (1 kHz) and send the
// latest setpoints at each sync; the drives interpolate between syncs.
// Heartbeat 0x700+node every k_heartbeat_ms; EMCY 0x080+node on a fault.
//
// Process data, little-endian (CiA 301):
//   RPDO1 0x200+node  [0..1] controlword 0x6040 u16  [2] modes of operation 0x6060 i8
//                     [3..6] target position 0x607A i32 (counts)                     dlc 7
//   RPDO2 0x300+node  [0..3] target velocity 0x60FF i32 (counts/s)
//                     [4..5] target torque 0x6071 i16 (per mille of rated torque)    dlc 6
//   TPDO1 0x180+node  [0..1] statusword 0x6041 u16  [2] modes of operation display 0x6061 i8
//                     [3..6] position actual value 0x6064 i32 (counts)               dlc 7
//   TPDO2 0x280+node  [0..3] velocity actual value 0x606C i32 (counts/s)
//                     [4..5] current actual value 0x6078 i16 (per mille of rated current)
//                     [6] error register 0x1001 u8                                    dlc 7
// In cyclic synchronous position mode the target velocity is the velocity feed-forward.
#pragma once

#include "tendril/port/types.hpp"

namespace tendril {
namespace canopen {
namespace lingxtend_bus {

// Number of drives: slider 1, slider 2, then the serial joints theta1..theta4.
constexpr u8 k_drives = 6;

// Node id of axis i (0-based: 0 slider 1, 1 slider 2, 2..5 theta1..theta4).
constexpr u8 node_id(u8 axis) { return static_cast<u8>(axis + 1); }

// Axis of a node id, or k_drives when the node is not one of ours.
constexpr u8 axis_of(u8 node) {
  return (node >= 1 && node <= k_drives) ? static_cast<u8>(node - 1) : k_drives;
}

// True for the two rail sliders (linear axes, metres), false for the revolute joints (radians).
constexpr bool is_slider(u8 axis) { return axis < 2; }

// Drive position units. Every drive has a 17-bit absolute encoder on its motor (131072
// counts per motor turn). Sliders: belt pulley of 40 mm per turn, no gearbox, so 1 count is
// 40 mm / 131072 = 0.305 um. Revolute joints: 50:1 harmonic gear, so one joint turn is
// 6 553 600 counts (1 count = 0.198 arc-seconds, 0.96 urad).
constexpr i32 k_encoder_counts_per_turn = 131072;
constexpr double k_slider_m_per_turn = 0.040;
constexpr double k_joint_gear_ratio = 50.0;

// Counts per SI unit of axis i: per metre for sliders, per radian for joints.
constexpr double counts_per_unit(u8 axis) {
  return is_slider(axis) ? k_encoder_counts_per_turn / k_slider_m_per_turn
                         : k_encoder_counts_per_turn * k_joint_gear_ratio / 6.283185307179586;
}

// Rated values behind the per-mille torque and current objects (0x6076, 0x6075).
constexpr double k_slider_rated_force_n = 200.0;   // at the carriage
constexpr double k_joint_rated_torque_nm = 20.0;   // at the joint, after the gear
constexpr double k_rated_current_a = 5.0;          // every drive, 48 V supply

// Heartbeat producer period of every drive (ms) and how many periods of silence make the
// master declare a drive lost.
constexpr u16 k_heartbeat_ms = 50;
constexpr u8 k_heartbeat_misses = 3;
// Consecutive SYNC cycles without a drive's TPDO1 before the master declares it lost.
constexpr u8 k_pdo_misses = 3;

// The master's own heartbeat (node k_master_node, every k_master_heartbeat_ms at the first
// sync cycle due), which every drive consumes (0x1016): silent for the consumer time, e.g.
// during a frame storm or with the PC stalled, a drive acts on its own (0x6007) and stops.
constexpr u8 k_master_node = 0x7F;
constexpr u16 k_master_heartbeat_ms = 20;
constexpr u16 k_comm_loss_ms = 100;  // the drives' consumer time, unless configured otherwise

}  // namespace lingxtend_bus
}  // namespace canopen
}  // namespace tendril
