// The SLCAN (Lawicel) text protocol of CAN-USB adapters: frames to lines, lines to frames or a
// precise reason why not, and the adapter commands.
//
// Every command and every received frame is one ASCII line ending in CR (0x0D):
//   tiiildd..   standard data frame: 3 hex digits of identifier, 1 of length, 2 per byte
//   Tiiiiiiiildd..  extended data frame: 8 hex digits of identifier (at most 0x1FFFFFFF)
//   riiil       standard remote frame (length, no data)
//   Riiiiiiiil  extended remote frame
// Adapter replies: CR alone = OK; BELL (0x07) = error (a command refused, the transmit queue
// full), sent without CR; "z" / "Z" + CR = a t / T frame was queued (Lawicel; some adapters
// send CR alone); "Vhhss" = hardware and software version; "Fhh" = status flags.
// Commands: S0..S8 set the bit rate (table below), O opens the channel, C closes it, V asks the
// version, F the status flags, Z0 turns receive timestamps off (Z1 would append 4 hex digits
// of milliseconds to each received frame; Tendril never turns them on).
//
// Encoding writes into a fixed buffer and decoding reads a string_view: neither allocates, so
// the servo-bus master can use them in its cycle. Hex digits are written in upper case and
// read in either case.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "tendril/canopen/frame.hpp"

namespace tendril::can::slcan {

using canopen::Frame;

// Largest 29-bit identifier.
inline constexpr std::uint32_t k_max_ext_id = 0x1FFFFFFF;
// Longest frame line: "T" + 8 + 1 + 16 hex digits + CR.
inline constexpr std::size_t k_max_frame_line = 27;
// Longest line the splitter keeps (without CR); longer ones are reported as too long.
inline constexpr std::size_t k_max_line = 64;
inline constexpr char k_cr = '\r';
inline constexpr char k_bell = '\a';

// ---- Adapter commands -------------------------------------------------------------------------

// The bit rates of S0..S8 (bit/s).
inline constexpr std::array<std::uint32_t, 9> k_bitrates = {
    10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};

// The S-command digit (0..8) of `bitrate` bit/s; nullopt when SLCAN has none for it.
std::optional<int> bitrate_code(std::uint32_t bitrate);
// "S8\r" for 1000000 bit/s; "" when the bit rate has no code.
std::string bitrate_command(std::uint32_t bitrate);
// "10k, 20k, 50k, 100k, 125k, 250k, 500k, 800k, 1M": the rates for messages.
std::string bitrate_list();

inline constexpr std::string_view k_open = "O\r";
inline constexpr std::string_view k_close = "C\r";
inline constexpr std::string_view k_version = "V\r";
inline constexpr std::string_view k_status_flags = "F\r";
inline constexpr std::string_view k_timestamps_off = "Z0\r";

// Status flags of an "F" reply (Lawicel): bit 0 receive FIFO full, 1 transmit FIFO full,
// 2 error warning, 3 data overrun, 5 error passive, 6 arbitration lost, 7 bus error.
inline constexpr std::uint8_t k_flag_rx_fifo_full = 1u << 0;
inline constexpr std::uint8_t k_flag_tx_fifo_full = 1u << 1;
inline constexpr std::uint8_t k_flag_error_warning = 1u << 2;
inline constexpr std::uint8_t k_flag_data_overrun = 1u << 3;
inline constexpr std::uint8_t k_flag_error_passive = 1u << 5;
inline constexpr std::uint8_t k_flag_arbitration_lost = 1u << 6;
inline constexpr std::uint8_t k_flag_bus_error = 1u << 7;
// "tx FIFO full, error passive" for the set flags, "none" for 0.
std::string status_flags_text(std::uint8_t flags);

// ---- Frames to lines --------------------------------------------------------------------------

// One encoded frame line, CR included.
struct Line {
  std::array<char, k_max_frame_line> text{};
  std::size_t size = 0;
  std::string_view view() const { return {text.data(), size}; }
};

// Encodes `f` as its line ("t6038" "2F60600008000000" "\r"). False, and `out` empty, when the
// frame cannot be sent: dlc above 8, a standard identifier above 0x7FF or an extended one above
// 0x1FFFFFFF.
bool encode(const Frame& f, Line& out);

// ---- Lines to frames --------------------------------------------------------------------------

// What a received line is.
enum class Kind : std::uint8_t {
  Frame,        // a data or remote frame: Decoded::frame
  Ok,           // CR alone: the last command succeeded
  Error,        // BELL: the last command failed
  TransmitAck,  // "z" / "Z": a frame was queued for sending
  Version,      // "V..." / "v...": Decoded::text is the version
  StatusFlags,  // "Fhh": Decoded::flags
  Malformed,    // none of these: Decoded::reason and Decoded::column tell why
};

// Why a line is malformed.
enum class Reason : std::uint8_t {
  None,
  UnknownCommand,  // the first character is not a frame or reply type
  BadHex,          // a character that must be a hex digit is not (at `column`)
  DlcTooLarge,     // the length digit is 9..F
  LengthMismatch,  // more or fewer characters than the length digit says
  IdOutOfRange,    // a standard identifier above 0x7FF or an extended one above 0x1FFFFFFF
  TooLong,         // longer than k_max_line (the splitter's report)
  Truncated,       // cut short by a BELL before its CR (the splitter's report)
};

struct Decoded {
  Kind kind = Kind::Malformed;
  Frame frame{};                // for Kind::Frame
  std::string_view text;        // for Kind::Version: the characters after V / v
  std::uint8_t flags = 0;       // for Kind::StatusFlags
  Reason reason = Reason::None; // for Kind::Malformed
  std::size_t column = 0;       // for BadHex: the offending character's index in the line
};

// Decodes one line, without its CR (the splitter strips it). A BELL is passed as the one
// character "\a". Never reads outside `line`.
Decoded decode(std::string_view line);

// A sentence for a malformed line: `bad hex digit 'G' at column 3`, `length 9 above 8`,
// `19 characters, a 5-byte frame needs 15`, `identifier 0x800 above 0x7FF`, `unknown command
// 'x'`, `longer than 64 characters`, `cut short by BELL`.
std::string reason_text(std::string_view line, const Decoded& d);

// `line` with every byte outside 0x20..0x7E written as \r, \n, \a, \t or \xNN, and backslash
// and double quote escaped: safe to print inside "...".
std::string printable(std::string_view line);

// ---- Cutting a byte stream into lines ---------------------------------------------------------

// Splits the bytes from an adapter into lines: CR ends a line, a BELL is a line of its own
// (the adapter sends it without CR), an LF right after a CR is skipped (adapters that end lines
// with CR LF) and elsewhere ends a line too. A line longer than k_max_line is discarded up to
// its CR and reported once, with its first k_max_line characters. Fixed storage, no allocation.
class LineSplitter {
 public:
  enum class Event : std::uint8_t {
    None,       // the byte was taken, no line is complete
    Line,       // line() holds a complete line (without CR); "\a" for a BELL
    TooLong,    // a line passed k_max_line; line() holds its head (see ended_by_bell())
    Truncated,  // a BELL came in the middle of a line: line() holds the partial line, and
                // the BELL counts as an error reply as well
  };

  // Takes one byte. After Line, TooLong or Truncated, line() is valid until the next push().
  Event push(char c);
  std::string_view line() const { return {out_.data(), out_size_}; }
  // True when the last line, too long or truncated one ended in a BELL (an error reply).
  bool ended_by_bell() const { return ended_by_bell_; }
  // Bytes of an unfinished line held.
  std::size_t pending() const { return size_; }
  // Forgets the unfinished line.
  void clear();

 private:
  std::array<char, k_max_line> buf_{};
  std::size_t size_ = 0;
  std::array<char, k_max_line> out_{};
  std::size_t out_size_ = 0;
  bool overflow_ = false;
  bool after_cr_ = false;
  bool ended_by_bell_ = false;
};

}  // namespace tendril::can::slcan
