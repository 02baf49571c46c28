// The one exception type of the controller link (serial ports, pseudo-terminals, the line
// client, the device server).
//
// A LinkError carries a result code and one sentence that names the port and what failed. The
// code is the controller's own when the controller refused a request (e.g. 201 joint_limit,
// thrown by LineClient::check), 100 invalid_argument or 402 line_too_long for a request the
// client refuses to send, and otherwise the host-only code 920 link_error: the port is missing,
// is not a terminal, is in use, hung up, or the controller did not answer in time. Like 900
// model_error and 910 tool_error, 920 is never sent over a link.
#pragma once

#include <stdexcept>
#include <string>

#include "tendril/status.hpp"

namespace tendril::link {

// Host-only code 920 `link_error`: the byte stream to the controller failed or timed out.
// (Not in status.hpp's enum, which lists the codes the core and the controller use.)
inline constexpr Status k_link_error = static_cast<Status>(920);

// The snake_case name of a code, including the host-only 920 `link_error`.
const char* link_status_name(Status s);

class LinkError : public std::runtime_error {
 public:
  // What went wrong, for callers that react differently (e.g. retry after a timeout).
  enum class Kind {
    Io,        // a system call failed: open, configure, read, write (the message has errno text)
    Timeout,   // nothing (or not enough) arrived in time
    HungUp,    // the other end closed the line or the device disappeared
    Refused,   // a request the client will not send (too long, a real-time byte inside)
    Protocol,  // a line that does not parse, or the controller answered with an error
  };

  // A failure with code 920 link_error.
  LinkError(Kind kind, const std::string& message);
  // A failure with another code (the controller's, or 100/402 for refused requests).
  LinkError(Kind kind, Status status, const std::string& message);

  Kind kind() const { return kind_; }
  // The result code (920 link_error unless the controller or a check gave another).
  Status status() const { return status_; }
  u16 code() const { return status_code(status_); }
  // snake_case name of the code.
  const char* name() const { return link_status_name(status_); }

 private:
  Kind kind_;
  Status status_;
};

// The system's text for an errno value ("No such file or directory").
std::string errno_text(int err);

}  // namespace tendril::link
