// Instantiates the CANopen codec for the ATmega2560: every encoder and decoder, the bring-up
// writes, the float unit conversions (templates) and the bit-time budget, compiled and linked by
// avr-g++ 5.4 against avr-libc. Results go to volatile storage so nothing is optimised away.
#include "tendril/canopen/bit_time.hpp"
#include "tendril/canopen/cia402.hpp"
#include "tendril/canopen/emcy.hpp"
#include "tendril/canopen/lingxtend_setup.hpp"
#include "tendril/canopen/lingxtend_units.hpp"
#include "tendril/canopen/nmt.hpp"
#include "tendril/canopen/pdo.hpp"
#include "tendril/canopen/sdo.hpp"

using namespace tendril;
using namespace tendril::canopen;

volatile float g_position_m = 0.25f;
volatile u8 g_node = 3;
volatile u32 g_sink;

namespace {
void sink(const Frame& f) {
  for (u8 i = 0; i < f.dlc; ++i) g_sink = g_sink + f.data[i] + f.id;
}
}  // namespace

int main() {
  const u8 node = g_node;
  const i32 counts = lingxtend_bus::to_counts<float>(0, g_position_m);
  const i16 torque = lingxtend_bus::to_torque_per_mille<float>(2, g_position_m);
  const Frame r1 = pdo::encode(node, pdo::Rpdo1{cia402::controlword(cia402::Command::EnableOperation),
                                                8, counts});
  const Frame r2 = pdo::encode(node, pdo::Rpdo2{counts, torque});
  sink(r1);
  sink(r2);
  pdo::Tpdo1 t1{};
  pdo::Tpdo2 t2{};
  if (pdo::decode(pdo::encode(node, pdo::Tpdo1{0x0637, 8, counts}), t1) == Status::Ok) {
    g_sink = static_cast<u32>(cia402::decode_state(t1.statusword)) +
             static_cast<u32>(cia402::next_toward_enabled(cia402::decode_state(t1.statusword)));
    g_position_m = lingxtend_bus::from_counts<float>(0, t1.position_actual);
  }
  if (pdo::decode(pdo::encode(node, pdo::Tpdo2{counts, torque, 0}), t2) == Status::Ok)
    g_position_m = lingxtend_bus::current_from_per_mille<float>(t2.current_actual);
  for (u8 i = 0; i < lingxtend_bus::k_setup_writes; ++i) {
    const lingxtend_bus::SdoWrite w = lingxtend_bus::setup_write(node, i);
    const Frame f = sdo::download_request(node, w.index, w.subindex, w.value, w.size);
    sdo::Request q{};
    if (sdo::decode_request(f, q) == Status::Ok) g_sink = q.value;
    sdo::Response r{};
    if (sdo::decode_response(sdo::download_response(node, w.index, w.subindex), r) == Status::Ok)
      g_sink = r.index;
  }
  emcy::Message m{};
  if (emcy::decode(emcy::encode(node, emcy::k_following_error, 0x21), m) == Status::Ok)
    g_sink = emcy::code_text(m.error_code)[0];
  u8 hb_node = 0;
  nmt::State s{};
  if (nmt::decode_heartbeat(nmt::heartbeat_frame(node, nmt::State::Operational), hb_node, s) ==
      Status::Ok)
    g_sink = hb_node;
  sink(nmt::command_frame(nmt::Command::Start, nmt::k_all_nodes));
  sink(nmt::sync_frame());
  g_sink = bit_time::lingxtend::min_sync_period_us(lingxtend_bus::k_drives, 1000000u + node,
                                                    bit_time::lingxtend::k_max_load_per_mille);
  return 0;
}
