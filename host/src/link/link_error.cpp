// LinkError and the names of the host-only link code.
#include "tendril/link/link_error.hpp"

#include <cstring>

namespace tendril::link {

const char* link_status_name(Status s) {
  return s == k_link_error ? "link_error" : status_name(s);
}

LinkError::LinkError(Kind kind, const std::string& message)
    : LinkError(kind, k_link_error, message) {}

LinkError::LinkError(Kind kind, Status status, const std::string& message)
    : std::runtime_error(message), kind_(kind), status_(status) {}

std::string errno_text(int err) {
  char buf[256];
  // The GNU strerror_r returns the text, which may or may not be in buf.
  return std::string(strerror_r(err, buf, sizeof buf));
}

}  // namespace tendril::link
