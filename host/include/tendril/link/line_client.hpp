// The host's side of the line protocol: one request at a time, one final reply each, and the
// controller's pushed lines delivered whenever they arrive.
//
// request() writes a line and reads until its final `ok` or `error`; `param`/`help`/`info`
// lines on the way are the answer's data. `status` and `event` lines may come at any moment,
// including between a request and its reply: they go to the handlers (or, without one, to a
// queue read with next_pushed()), and every event is also kept for wait_event(). Handlers run
// on the caller's thread, inside request()/poll()/wait_event(); they may call send_realtime()
// but not request(). The client is not thread-safe: one thread uses it.
//
// Replies come in order and every request gets exactly one (docs/protocol.md). When a request
// times out its reply is still owed, so the client counts it and discards the next final reply
// (and its data) instead of mistaking it for the answer to the following request; an
// `event boot` (the controller restarted) cancels every owed reply.
//
// Received lines that end in a valid `*HH` lose it before they are sorted (the controller
// checksums its lines while the host does). With checksums on, a line whose `*HH` is wrong is
// discarded and counted: a damaged reply is never acted on (the request times out instead).
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tendril/link/byte_stream.hpp"
#include "tendril/link/line_assembler.hpp"
#include "tendril/link/status_fields.hpp"
#include "tendril/port/types.hpp"
#include "tendril/status.hpp"

namespace tendril::link {

// The answer to one request.
struct Response {
  bool ok = false;                // the final line was `ok`
  Status status = Status::Ok;     // Ok, or the error's code
  u16 code = 0;                   // status as a number
  std::string name;               // "ok", or the error's name ("joint_limit")
  std::string message;            // the error's message; for `ok`, any text after the word
  std::vector<std::string> data;  // param/help/info lines before the final reply, in order
  std::string line;               // the final line as received
  std::string request;            // the request it answers (without checksum)
};

struct LineClientOptions {
  bool checksum = false;         // append `*HH` to every request
  std::size_t max_line = 1024;   // longest received line kept (bytes, without terminator)
  std::size_t max_request = 96;  // longest request sent, checksum included (the controller's
                                 // receive buffer, protocol::k_max_line)
  std::size_t max_kept = 256;    // pushed lines (and events) kept unread; the oldest go first
  Nanoseconds default_timeout = std::chrono::seconds(5);  // for request() without a timeout
  // While it waits, the client sends a status query '?' when it has sent nothing for this
  // long, so that the controller's link timeout (a crashed host stops the arm) sees it alive;
  // the status lines go where pushed status lines go. 0: never.
  Nanoseconds keep_alive = Nanoseconds::zero();
};

class LineClient {
 public:
  using StatusHandler = std::function<void(const StatusFields&)>;
  using LineHandler = std::function<void(const std::string&)>;
  using EventPredicate = std::function<bool(const std::string&)>;

  explicit LineClient(ByteStream& stream, LineClientOptions options = {});

  // Sends `line` and waits up to `timeout` for its final reply. LinkError: Timeout naming the
  // request, the port and the wait; Refused for a line the controller would mangle (see
  // check_request); HungUp or Io from the stream; Protocol if the controller restarted.
  Response request(std::string_view line, Nanoseconds timeout);
  // As above with options.default_timeout.
  Response request(std::string_view line) { return request(line, options_.default_timeout); }
  // As request(), but an `error` reply throws LinkError Protocol with the controller's code,
  // naming the request: "move 0 0 0: error 200 out_of_reach: ...".
  Response request_ok(std::string_view line, Nanoseconds timeout);

  // Sends one real-time byte ('?', '!', '~' or 0x18) at once; LinkError Refused for others.
  void send_realtime(u8 byte);
  // Sends '?' and waits for the status line it produces.
  StatusFields query_status(Nanoseconds timeout);

  // Waits for an event line for which `accept` is true, looking first at events already
  // received and not yet taken; returns it and forgets it. `what` names it in the timeout
  // message. Other events are kept.
  std::string wait_event(const EventPredicate& accept, Nanoseconds timeout,
                         std::string_view what = "the event");
  // Waits for `event NAME ...` (e.g. "motion_complete"). An `event alarm CODE NAME: MESSAGE`
  // arriving first throws LinkError Protocol with the alarm's code.
  std::string wait_event(std::string_view name, Nanoseconds timeout);
  // Forgets the events kept for wait_event (e.g. before starting a motion).
  void clear_events() { events_.clear(); }

  // Reads what arrives within `timeout` (and whatever follows at once) and dispatches it.
  // Returns the number of lines handled. With keep_alive, reads for the whole `timeout`.
  std::size_t poll(Nanoseconds timeout);

  // Handlers for pushed lines; an empty function removes one. Lines without a handler go to
  // the queue read by next_pushed(). The `other` handler gets lines that fit nowhere: unknown
  // first words, or replies nobody asked for.
  void on_status(StatusHandler handler) { on_status_ = std::move(handler); }
  void on_event(LineHandler handler) { on_event_ = std::move(handler); }
  void on_other(LineHandler handler) { on_other_ = std::move(handler); }
  // The oldest pushed line no handler took, or nullopt.
  std::optional<std::string> next_pushed();

  // The newest status line received, if any.
  const std::optional<StatusFields>& last_status() const { return last_status_; }
  // Replies still owed by requests that timed out.
  std::size_t owed_replies() const { return owed_; }
  // Counters since construction: pushed lines dropped from a full queue, replies (and data)
  // discarded as belonging to timed-out requests, lines that fit nowhere, over-long lines,
  // lines discarded for a wrong checksum.
  std::size_t dropped_pushed() const { return dropped_pushed_; }
  std::size_t stale_discarded() const { return stale_discarded_; }
  std::size_t unexpected_lines() const { return unexpected_; }
  std::size_t overlong_lines() const { return assembler_.overflows(); }
  std::size_t bad_checksums() const { return bad_checksums_; }

  // Throws LinkError Refused if `line` cannot be sent as a request: empty, a line break or
  // another control character, a real-time byte (the controller would act on it and remove
  // it), `*` when checksums are on, or longer than options.max_request.
  void check_request(std::string_view line) const;
  // The bytes request() sends for `line`: with `*HH` if checksums are on, and LF.
  std::string encode_request(std::string_view line) const;

  ByteStream& stream() { return stream_; }
  const LineClientOptions& options() const { return options_; }

 private:
  bool pump(Nanoseconds timeout);
  void dispatch_ready();
  void dispatch(std::string line);
  void push_kept(std::deque<std::string>& queue, std::string line, bool counted);
  void unexpected(const std::string& line);
  std::string waited(Nanoseconds timeout) const;

  ByteStream& stream_;
  LineClientOptions options_;
  LineAssembler assembler_;
  std::chrono::steady_clock::time_point last_sent_ = std::chrono::steady_clock::now();

  bool busy_ = false;       // inside request/poll/wait_event: handlers may not re-enter
  bool in_flight_ = false;  // a request is waiting for its final reply
  bool restarted_ = false;  // an `event boot` came while a request was in flight
  Response response_;       // the answer being collected
  bool done_ = false;       // response_ is complete
  std::size_t owed_ = 0;
  std::size_t status_count_ = 0;      // status lines received
  std::size_t lines_dispatched_ = 0;  // lines of any kind received

  StatusHandler on_status_;
  LineHandler on_event_;
  LineHandler on_other_;
  std::deque<std::string> pushed_;
  std::deque<std::string> events_;
  std::optional<StatusFields> last_status_;

  std::size_t dropped_pushed_ = 0;
  std::size_t stale_discarded_ = 0;
  std::size_t unexpected_ = 0;
  std::size_t bad_checksums_ = 0;
};

}  // namespace tendril::link
