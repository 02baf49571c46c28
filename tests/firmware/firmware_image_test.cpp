// The firmware image itself: it fits the ATmega2560 (and how it compares with the size
// targets), the Intel hex for avrdude holds exactly the image's flash bytes, and the outputs
// are off from the first instructions after a reset, before main() runs.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "pins.hpp"
#include "tendril/hil/elf_image.hpp"
#include "tendril/hil/mega_arm.hpp"
#include "tendril/hil/mega_board.hpp"
#include "tendril/hil/z_clobber_scan.hpp"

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

// Little-endian bytes of AVR instruction words.
std::vector<std::uint8_t> code_of(std::initializer_list<std::uint16_t> words) {
  std::vector<std::uint8_t> b;
  for (std::uint16_t w : words) {
    b.push_back(static_cast<std::uint8_t>(w & 0xFF));
    b.push_back(static_cast<std::uint8_t>(w >> 8));
  }
  return b;
}

// The sequence avr-gcc 5.4 once produced in the controller (movw r14, r16; ldi r31, 0x06;
// sub r14, r31; ldi r31, 0xFC; sbc r15, r31; subi r30, 0x8C; sbci r31, 0x02; ldi r18, 0x35;
// ld r22, Z): Z's high byte is the scratch's 0xFC when Z is used.
constexpr std::uint16_t k_movw_r14_r16 = 0x0178, k_ldi_r31_06 = 0xE0F6, k_sub_r14_r31 = 0x1AEF,
                        k_ldi_r31_fc = 0xEFFC, k_sbc_r15_r31 = 0x0AFF, k_subi_r30 = 0x58EC,
                        k_sbci_r31 = 0x40F2, k_ldi_r18 = 0xE325, k_ld_r22_z = 0x8160,
                        k_movw_r30_r14 = 0x01F7, k_rcall = 0xD000, k_ldi_r31_08 = 0xE0F8,
                        k_ldi_r30_00 = 0xE0E0;

TEST(FirmwareImage, ScanFindsTheZClobber) {
  const auto bad = code_of({k_movw_r14_r16, k_ldi_r31_06, k_sub_r14_r31, k_ldi_r31_fc,
                            k_sbc_r15_r31, k_subi_r30, k_sbci_r31, k_ldi_r18, k_ld_r22_z});
  const auto found = hil::scan_z_clobbers(bad, 0x5000);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].address, 0x5002u) << "the ldi r31 that starts the scratch use";
  EXPECT_EQ(found[0].use, 0x500Cu) << "the sbci r31 that computes with it";
  // Without the pointer arithmetic the load through Z is the use.
  const auto load = code_of({k_ldi_r31_06, k_sub_r14_r31, k_ldi_r18, k_ld_r22_z});
  ASSERT_EQ(hil::scan_z_clobbers(load, 0).size(), 1u);
  EXPECT_EQ(hil::scan_z_clobbers(load, 0)[0].use, 6u);
}

TEST(FirmwareImage, ScanPassesCodeThatReloadsZ) {
  // Z loaded again (movw r30, r14) after the scratch use: correct code.
  EXPECT_TRUE(hil::scan_z_clobbers(code_of({k_ldi_r31_06, k_sub_r14_r31, k_movw_r30_r14,
                                             k_subi_r30, k_sbci_r31, k_ld_r22_z}),
                                   0)
                  .empty());
  // A fresh ldi r30 / ldi r31 pair: a new address.
  EXPECT_TRUE(hil::scan_z_clobbers(code_of({k_ldi_r31_06, k_sub_r14_r31, k_ldi_r30_00,
                                             k_ldi_r31_08, k_ld_r22_z}),
                                   0)
                  .empty());
  // A call in between: Z is dead across it, whatever follows is another path.
  EXPECT_TRUE(
      hil::scan_z_clobbers(code_of({k_ldi_r31_06, k_sub_r14_r31, k_rcall, k_ld_r22_z}), 0)
          .empty());
  // r31 as scratch with no use of Z.
  EXPECT_TRUE(hil::scan_z_clobbers(code_of({k_ldi_r31_06, k_sub_r14_r31, k_ldi_r18}), 0).empty());
}

// No function of the image has the pattern: a load or store through a broken Z would read or
// write a wrong address, a fault no test of the behaviour is sure to reach.
TEST(FirmwareImage, NoZPointerClobberedAsScratch) {
  const hil::ElfImage image(hil::default_firmware_elf());
  ASSERT_GT(image.text().size(), 1000u);
  const std::vector<hil::ZClobber> found = hil::scan_z_clobbers(image);
  for (const hil::ZClobber& z : found) {
    ADD_FAILURE() << "r31 loaded as a scratch at 0x" << std::hex << z.address
                  << " while Z is used at 0x" << z.use << " in " << z.function
                  << " (avr-gcc 5.4 miscompilation: docs/firmware.md)";
  }
  EXPECT_TRUE(found.empty());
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
