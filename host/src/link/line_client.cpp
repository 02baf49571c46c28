// LineClient: requests and their replies, pushed lines, events, owed replies.
#include "tendril/link/line_client.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"

namespace tendril::link {

namespace {

using SteadyClock = std::chrono::steady_clock;

// Sets a flag for the lifetime of a scope.
class FlagScope {
 public:
  explicit FlagScope(bool& flag) : flag_(flag) { flag_ = true; }
  FlagScope(const FlagScope&) = delete;
  FlagScope& operator=(const FlagScope&) = delete;
  ~FlagScope() { flag_ = false; }

 private:
  bool& flag_;
};

// A request as quoted in messages: at most 40 characters, control bytes as \xHH.
std::string quoted(std::string_view line) {
  constexpr std::size_t k_max = 40;
  std::string out = "'";
  for (char ch : line.substr(0, k_max)) {
    const u8 c = static_cast<u8>(ch);
    if (c < 0x20 || c >= 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + (line.size() > k_max ? "...'" : "'");
}

bool is_realtime(u8 c) {
  return c == '?' || c == '!' || c == '~' || c == 0x18;
}

std::string hex_byte(u8 c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", c);
  return buf;
}

}  // namespace

LineClient::LineClient(ByteStream& stream, LineClientOptions options)
    : stream_(stream), options_(options), assembler_(options.max_line) {}

std::string LineClient::waited(Nanoseconds timeout) const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", std::chrono::duration<double>(timeout).count());
  return buf;
}

void LineClient::check_request(std::string_view line) const {
  const auto refuse = [&](Status s, const std::string& why) {
    throw LinkError(LinkError::Kind::Refused, s, "request " + quoted(line) + " " + why);
  };
  if (line.empty()) refuse(Status::InvalidArgument, "is empty");
  for (char ch : line) {
    const u8 c = static_cast<u8>(ch);
    if (is_realtime(c)) {
      refuse(Status::InvalidArgument,
             "contains the real-time byte " + hex_byte(c) +
                 ", which the controller acts on at once and removes (use send_realtime)");
    }
    if (c == '\n' || c == '\r') refuse(Status::InvalidArgument, "contains a line break");
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      refuse(Status::InvalidArgument, "contains the control character " + hex_byte(c));
    }
    if (c == '*' && options_.checksum) {
      refuse(Status::InvalidArgument, "contains '*', which separates the checksum");
    }
  }
  const std::size_t length = line.size() + (options_.checksum ? 3 : 0);
  if (length > options_.max_request) {
    refuse(Status::LineTooLong, "is " + std::to_string(length) +
                                    " characters long; the controller takes at most " +
                                    std::to_string(options_.max_request));
  }
}

std::string LineClient::encode_request(std::string_view line) const {
  std::string out = options_.checksum ? with_checksum(line) : std::string(line);
  out += '\n';
  return out;
}

Response LineClient::request(std::string_view line, Nanoseconds timeout) {
  if (busy_) {
    throw LinkError(LinkError::Kind::Refused,
                    "request " + quoted(line) + " made from inside a line handler");
  }
  check_request(line);
  const std::string bytes = encode_request(line);
  const FlagScope busy(busy_);
  const auto deadline = SteadyClock::now() + timeout;
  const std::size_t overlong_before = assembler_.overflows();
  const std::size_t owed_before = owed_;
  const std::size_t bad_before = bad_checksums_;
  response_ = Response{};
  response_.request = std::string(line);
  done_ = false;
  restarted_ = false;
  const FlagScope in_flight(in_flight_);
  stream_.write(bytes, timeout);
  last_sent_ = SteadyClock::now();
  while (!done_) {
    if (restarted_) {
      throw LinkError(LinkError::Kind::Protocol, "the controller on " + stream_.name() +
                                                     " restarted (event boot) while " +
                                                     quoted(line) + " waited for its reply");
    }
    const auto left = deadline - SteadyClock::now();
    if (left <= Nanoseconds::zero()) {
      ++owed_;
      std::string extra;
      if (owed_before > 0) {
        extra += "; " + std::to_string(owed_before) + " earlier request(s) had not been answered";
      }
      if (bad_checksums_ > bad_before) {
        extra += "; " + std::to_string(bad_checksums_ - bad_before) +
                 " line(s) with a wrong checksum discarded";
      }
      if (assembler_.overflows() > overlong_before) {
        extra += "; " + std::to_string(assembler_.overflows() - overlong_before) +
                 " over-long line(s) discarded";
      }
      throw LinkError(LinkError::Kind::Timeout, "no reply to " + quoted(line) + " from " +
                                                    stream_.name() + " within " + waited(timeout) +
                                                    extra);
    }
    pump(left);
  }
  return std::move(response_);
}

Response LineClient::request_ok(std::string_view line, Nanoseconds timeout) {
  Response r = request(line, timeout);
  if (!r.ok)
    throw LinkError(LinkError::Kind::Protocol, r.status, std::string(line) + ": " + r.line);
  return r;
}

void LineClient::send_realtime(u8 byte) {
  if (!is_realtime(byte)) {
    throw LinkError(
        LinkError::Kind::Refused, Status::InvalidArgument,
        "byte " + hex_byte(byte) + " is not a real-time command ('?', '!', '~' or 0x18)");
  }
  stream_.write(&byte, 1);
  last_sent_ = SteadyClock::now();
}

StatusFields LineClient::query_status(Nanoseconds timeout) {
  if (busy_) throw LinkError(LinkError::Kind::Refused, "status query from inside a line handler");
  const FlagScope busy(busy_);
  const auto deadline = SteadyClock::now() + timeout;
  const std::size_t before = status_count_;
  send_realtime('?');
  while (status_count_ == before) {
    const auto left = deadline - SteadyClock::now();
    if (left <= Nanoseconds::zero()) {
      throw LinkError(LinkError::Kind::Timeout, "no status line from " + stream_.name() +
                                                    " within " + waited(timeout) +
                                                    " of the status query '?'");
    }
    pump(left);
  }
  return *last_status_;
}

std::string LineClient::wait_event(const EventPredicate& accept, Nanoseconds timeout,
                                   std::string_view what) {
  if (busy_) throw LinkError(LinkError::Kind::Refused, "event wait from inside a line handler");
  const FlagScope busy(busy_);
  const auto deadline = SteadyClock::now() + timeout;
  while (true) {
    for (auto it = events_.begin(); it != events_.end(); ++it) {
      if (accept(*it)) {
        std::string line = std::move(*it);
        events_.erase(it);
        return line;
      }
    }
    const auto left = deadline - SteadyClock::now();
    if (left <= Nanoseconds::zero()) {
      throw LinkError(LinkError::Kind::Timeout, "no " + std::string(what) + " from " +
                                                    stream_.name() + " within " + waited(timeout));
    }
    pump(left);
  }
}

std::string LineClient::wait_event(std::string_view name, Nanoseconds timeout) {
  const auto event_name = [](const std::string& line) {
    return first_word(after_first_word(line));
  };
  std::string line = wait_event(
      [&](const std::string& l) { return event_name(l) == name || event_name(l) == "alarm"; },
      timeout, "'event " + std::string(name) + "'");
  if (event_name(line) != name) {
    const ErrorReply alarm = parse_coded_message(after_first_word(after_first_word(line)));
    throw LinkError(LinkError::Kind::Protocol, alarm.status,
                    "alarm on " + stream_.name() + " while waiting for 'event " +
                        std::string(name) + "': " + line);
  }
  return line;
}

std::size_t LineClient::poll(Nanoseconds timeout) {
  if (busy_) throw LinkError(LinkError::Kind::Refused, "poll from inside a line handler");
  const FlagScope busy(busy_);
  std::size_t handled = 0;
  const auto count_pump = [&](Nanoseconds t) {
    const std::size_t lines_before = lines_dispatched_;
    const bool got = pump(t);
    handled += lines_dispatched_ - lines_before;
    return got;
  };
  if (options_.keep_alive > Nanoseconds::zero()) {
    // The keep-alive's own status lines arrive every keep_alive: wait out the whole time.
    const auto deadline = SteadyClock::now() + timeout;
    auto left = timeout;
    do {
      count_pump(left > Nanoseconds::zero() ? left : Nanoseconds::zero());
      left = deadline - SteadyClock::now();
    } while (left > Nanoseconds::zero());
    return handled;
  }
  bool got = count_pump(timeout);
  for (int i = 0; got && i < 64; ++i) got = count_pump(Nanoseconds::zero());
  return handled;
}

std::optional<std::string> LineClient::next_pushed() {
  if (pushed_.empty()) return std::nullopt;
  std::string line = std::move(pushed_.front());
  pushed_.pop_front();
  return line;
}

bool LineClient::pump(Nanoseconds timeout) {
  if (options_.keep_alive > Nanoseconds::zero()) {
    const auto due = last_sent_ + options_.keep_alive;
    if (SteadyClock::now() >= due) {
      const u8 query = '?';
      stream_.write(&query, 1);
      last_sent_ = SteadyClock::now();
    }
    timeout = std::min<Nanoseconds>(timeout, last_sent_ + options_.keep_alive - SteadyClock::now());
    if (timeout < Nanoseconds::zero()) timeout = Nanoseconds::zero();
  }
  char buf[1024];
  const std::size_t n = stream_.read(buf, sizeof buf, timeout);
  if (n > 0) assembler_.feed(buf, n);
  dispatch_ready();
  return n > 0;
}

void LineClient::dispatch_ready() {
  while (std::optional<std::string> line = assembler_.next()) dispatch(std::move(*line));
}

void LineClient::push_kept(std::deque<std::string>& queue, std::string line, bool counted) {
  if (options_.max_kept == 0) return;
  while (queue.size() >= options_.max_kept) {
    queue.pop_front();
    if (counted) ++dropped_pushed_;
  }
  queue.push_back(std::move(line));
}

void LineClient::unexpected(const std::string& line) {
  ++unexpected_;
  if (on_other_) on_other_(line);
}

void LineClient::dispatch(std::string line) {
  ++lines_dispatched_;
  std::string_view text;
  switch (split_checksum(line, text)) {
    case ChecksumState::None:
      break;
    case ChecksumState::Valid:
      line.resize(text.size());
      break;
    case ChecksumState::Wrong:
      if (options_.checksum) {
        ++bad_checksums_;
        unexpected(line);
        return;
      }
      break;  // without checksums on, "*HH" is probably just text
  }
  const bool collecting = in_flight_ && !done_;
  switch (classify_line(line)) {
    case LineKind::Status:
      ++status_count_;
      last_status_ = StatusFields::parse(line);
      if (on_status_) {
        on_status_(*last_status_);
      } else {
        push_kept(pushed_, std::move(line), true);
      }
      return;
    case LineKind::Event:
      if (first_word(after_first_word(line)) == "boot") {
        owed_ = 0;  // a restarted controller owes nothing
        if (collecting) restarted_ = true;
      }
      push_kept(events_, line, false);
      if (on_event_) {
        on_event_(line);
      } else {
        push_kept(pushed_, std::move(line), true);
      }
      return;
    case LineKind::Data:
      if (owed_ > 0) {
        ++stale_discarded_;
      } else if (collecting) {
        response_.data.push_back(std::move(line));
      } else {
        unexpected(line);
      }
      return;
    case LineKind::Ok:
    case LineKind::Error:
      if (owed_ > 0) {
        --owed_;
        ++stale_discarded_;
      } else if (collecting) {
        if (classify_line(line) == LineKind::Ok) {
          response_.ok = true;
          response_.status = Status::Ok;
          response_.code = 0;
          response_.name = "ok";
          response_.message = std::string(after_first_word(line));
        } else {
          ErrorReply e = parse_error_line(line);
          response_.ok = false;
          response_.status = e.status;
          response_.code = e.code;
          response_.name = std::move(e.name);
          response_.message = std::move(e.message);
        }
        response_.line = std::move(line);
        done_ = true;
      } else {
        unexpected(line);
      }
      return;
    case LineKind::Unknown:
      unexpected(line);
      return;
  }
}

}  // namespace tendril::link
