// The firmware image itself: it fits the ATmega2560 (and how it compares with the size
// targets), the Intel hex for avrdude holds exactly the image's flash bytes, and the outputs
// are off from the first instructions after a reset, before main() runs.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "pins.hpp"
#include "tendril/hil/elf_image.hpp"
#include "tendril/hil/mega_arm.hpp"
#include "tendril/hil/mega_board.hpp"

namespace tendril {
namespace {

namespace pins = firmware::pins;

constexpr u32 k_flash_target = 64 * 1024;  // the size targets of the firmware's design
constexpr u32 k_ram_target = 4 * 1024;
constexpr u32 k_flash_limit = 256 * 1024 - 8 * 1024;  // the Mega's flash less its bootloader
constexpr u32 k_ram_limit = 8 * 1024 - 2 * 1024;      // SRAM, leaving 2 KiB for the stack

TEST(FirmwareImage, FitsTheAtmega2560) {
  const hil::ElfImage image(hil::default_firmware_elf());
  const hil::ImageSize z = image.size();
  ASSERT_GT(z.text, 0u);
  std::cout << "tendril-mega.elf: flash " << z.flash() << " bytes (.text " << z.text << " + .data "
            << z.data << "), target " << k_flash_target << ": "
            << (z.flash() <= k_flash_target ? "within" : "over by ")
            << (z.flash() <= k_flash_target ? 0 : z.flash() - k_flash_target) << "\n";
  std::cout << "tendril-mega.elf: static RAM " << z.static_ram() << " bytes (.data " << z.data
            << " + .bss " << z.bss << " + .noinit " << z.noinit << "), target " << k_ram_target
            << ": " << (z.static_ram() <= k_ram_target ? "within" : "over by ")
            << (z.static_ram() <= k_ram_target ? 0 : z.static_ram() - k_ram_target) << "\n";
  RecordProperty("flash_bytes", static_cast<int>(z.flash()));
  RecordProperty("static_ram_bytes", static_cast<int>(z.static_ram()));
  EXPECT_LE(z.flash(), k_flash_limit);
  EXPECT_LE(z.static_ram(), k_ram_limit);
  EXPECT_LE(z.static_ram(), k_ram_target);
}

// Sums the data bytes of an Intel hex file (record type 00) and checks every record's sum.
u32 hex_data_bytes(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  u32 n = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    EXPECT_EQ(line[0], ':') << line;
    u32 sum = 0;
    for (std::size_t i = 1; i + 1 < line.size(); i += 2)
      sum += std::stoul(line.substr(i, 2), nullptr, 16);
    EXPECT_EQ(sum & 0xFF, 0u) << "bad checksum: " << line;
    if (line.substr(7, 2) == "00")
      n += static_cast<u32>(std::stoul(line.substr(1, 2), nullptr, 16));
  }
  return n;
}

TEST(FirmwareImage, HexHoldsTheFlashBytes) {
  const std::string elf = hil::default_firmware_elf();
  const std::string hex = elf.substr(0, elf.size() - 4) + ".hex";
  EXPECT_EQ(hex_data_bytes(hex), hil::ElfImage(elf).size().flash());
}

TEST(FirmwareImage, OutputsOffBeforeMain) {
  hil::MegaBoard board(hil::default_firmware_elf());
  const auto main_fn = board.image().find("main");
  ASSERT_TRUE(main_fn);
  // Run the reset code instruction by instruction until main() is reached.
  struct Watch : hil::StepObserver {
    u32 main_at = 0;
    u64 main_cycle = 0;
    void on_step(const hil::Step& s) override {
      if (main_cycle == 0 && s.pc_next == main_at) main_cycle = s.cycle + s.cycles;
    }
  } w;
  w.main_at = main_fn->address;
  board.set_observer(&w);
  board.run_until(64);
  for (usize i = 0; i < 3; ++i) {
    EXPECT_TRUE(board.is_output(pins::enable(i))) << "ENABLE " << i + 1 << " after 64 cycles";
    EXPECT_FALSE(board.level(pins::enable(i))) << "ENABLE " << i + 1;
    EXPECT_TRUE(board.is_output(pins::in1(i)));
    EXPECT_TRUE(board.is_output(pins::in2(i)));
  }
  EXPECT_TRUE(board.is_output(pins::servo()));
  EXPECT_FALSE(board.level(pins::servo()));
  EXPECT_EQ(w.main_cycle, 0u) << "main() ran within the first 64 cycles";
  board.run_for_s(0.01);
  EXPECT_GT(w.main_cycle, 64u) << "main() reached only after the outputs were off";
  board.set_observer(nullptr);
}

}  // namespace
}  // namespace tendril
