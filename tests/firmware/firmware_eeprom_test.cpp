// The stored parameters in the simulated Mega's EEPROM: a corrupt image and an image of an
// older layout are detected at power-up (516 and 517, in the boot event and as the latched
// alarm, with the defaults running); an erased EEPROM is a quiet first start; a `set` is
// written in the background and survives a reset of the board.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hil_board.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/controller/param_store.hpp"

namespace tendril {
namespace {

using test::HilBoard;
using test::seconds;

std::vector<u8> default_image() {
  u8 img[controller::k_param_image_size];
  controller::serialize_params(controller::default_params(worm3dof::default_model<float>()), img);
  return std::vector<u8>(img, img + controller::k_param_image_size);
}

HilBoard with_eeprom(std::vector<u8> image) {
  hil::MegaArmOptions o;
  o.eeprom = std::move(image);
  return HilBoard(std::move(o));
}

bool starts_with(const std::string& s, const std::string& p) {
  return s.rfind(p, 0) == 0;
}

TEST(FirmwareEeprom, ErasedIsAQuietFirstStart) {
  HilBoard b;
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  EXPECT_EQ(b.client.query_status(seconds(1)).text("fault"), "none");
}

TEST(FirmwareEeprom, ValidImageIsLoaded) {
  std::vector<u8> img = default_image();
  // speed_mm_s = 150, with the CRC made right again.
  u8 raw[controller::k_param_image_size];
  auto p = controller::default_params(worm3dof::default_model<float>());
  p[controller::ParamId::SpeedMmS] = 150.0f;
  controller::serialize_params(p, raw);
  img.assign(raw, raw + controller::k_param_image_size);
  HilBoard b = with_eeprom(img);
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  const link::Response r = b.client.request_ok("get speed_mm_s", seconds(1));
  ASSERT_FALSE(r.data.empty());
  EXPECT_NE(r.data[0].find("150"), std::string::npos) << r.data[0];
}

TEST(FirmwareEeprom, CorruptImageRaises516AtBoot) {
  std::vector<u8> img = default_image();
  img[20] ^= 0x40;  // a value's bit flipped: the CRC no longer matches
  HilBoard b = with_eeprom(img);
  const std::string boot = b.boot();
  EXPECT_TRUE(starts_with(boot, "event boot worm3dof 0.1.0 516 params_corrupt")) << boot;
  const std::string alarm = b.client.wait_event("alarm", seconds(1));
  EXPECT_TRUE(starts_with(alarm, "event alarm 516")) << alarm;
  EXPECT_EQ(b.client.query_status(seconds(1)).text("fault"), "params_corrupt");
  EXPECT_TRUE(b.arm.outputs_off());
  // The defaults run; `clear` stores them, so the next power-up is clean.
  b.client.request_ok("clear", seconds(1));
  ASSERT_GE(
      b.time_until([&] { return b.arm.board().eeprom()[20] == default_image()[20]; }, 2.0, 1e-3), 0)
      << "the defaults were not written back";
  b.arm.run_for(0.1);
  const std::vector<u8> stored = b.arm.board().eeprom();
  EXPECT_EQ(std::vector<u8>(stored.begin(), stored.begin() + controller::k_param_image_size),
            default_image());
}

TEST(FirmwareEeprom, ValueOutOfRangeRaises516NamingIt) {
  auto p = controller::default_params(worm3dof::default_model<float>());
  p.v[static_cast<usize>(controller::ParamId::SpeedMmS)] = 5000.0f;  // above 1500, CRC valid
  u8 raw[controller::k_param_image_size];
  controller::serialize_params(p, raw);
  HilBoard b = with_eeprom(std::vector<u8>(raw, raw + controller::k_param_image_size));
  const std::string boot = b.boot();
  EXPECT_TRUE(starts_with(boot, "event boot worm3dof 0.1.0 516 params_corrupt")) << boot;
  EXPECT_EQ(b.client.query_status(seconds(1)).text("fault"), "params_corrupt");
}

TEST(FirmwareEeprom, OldVersionRaises517AtBoot) {
  std::vector<u8> img = default_image();
  img[2] = static_cast<u8>(controller::k_param_version - 1);  // an older layout
  HilBoard b = with_eeprom(img);
  const std::string boot = b.boot();
  EXPECT_TRUE(starts_with(boot, "event boot worm3dof 0.1.0 517 params_version")) << boot;
  const std::string alarm = b.client.wait_event("alarm", seconds(1));
  EXPECT_TRUE(starts_with(alarm, "event alarm 517")) << alarm;
  EXPECT_EQ(b.client.query_status(seconds(1)).text("fault"), "params_version");
}

TEST(FirmwareEeprom, SetIsWrittenInTheBackgroundAndSurvivesAReset) {
  HilBoard b;
  b.boot();
  const double t0 = b.arm.now_s();
  b.client.request_ok("set speed_mm_s 150", seconds(1));
  const double reply = b.arm.now_s() - t0;
  EXPECT_LT(reply, 0.01) << "the reply does not wait for the EEPROM (3.4 ms a byte)";
  // The stored image parses to the new value once the bytes are written.
  auto stored_speed = [&] {
    const std::vector<u8> e = b.arm.board().eeprom();
    u8 img[controller::k_param_image_size];
    std::copy_n(e.begin(), controller::k_param_image_size, img);
    controller::Params<float> p;
    const auto r = controller::parse_params(img, true, worm3dof::default_model<float>(), p);
    return r.outcome == controller::LoadOutcome::Loaded ? p[controller::ParamId::SpeedMmS] : -1.0f;
  };
  ASSERT_GE(b.time_until([&] { return stored_speed() == 150.0f; }, 3.0, 1e-3), 0);
  b.arm.board().reset();
  EXPECT_EQ(b.boot(), "event boot worm3dof 0.1.0");
  const link::Response r = b.client.request_ok("get speed_mm_s", seconds(1));
  ASSERT_FALSE(r.data.empty());
  EXPECT_NE(r.data[0].find("150"), std::string::npos) << r.data[0];
}

}  // namespace
}  // namespace tendril
