// LineClient against a scripted stream: what it sends, how it sorts what comes back.
#include "tendril/link/line_client.hpp"

#include <gtest/gtest.h>

#include "script_stream.hpp"
#include "tendril/link/line_format.hpp"
#include "tendril/link/link_error.hpp"

namespace tendril::link {
namespace {

using namespace std::chrono_literals;
using test::ScriptStream;

// A stream that answers each request (by its text without LF) with `reply`.
struct Answering {
  ScriptStream stream;
  std::vector<std::string> requests;
  std::function<std::string(const std::string&)> reply;

  Answering() {
    stream.on_write = [this](const std::string& block) {
      if (block.size() == 1 && block[0] != '\n') return;  // a real-time byte
      requests.push_back(block.substr(0, block.size() - 1));
      if (reply) stream.add(reply(requests.back()));
    };
  }
};

TEST(LineClient, RequestWritesOneLineAndReadsItsOk) {
  Answering a;
  a.reply = [](const std::string&) { return "ok\n"; };
  LineClient client(a.stream);
  const Response r = client.request("ping", 1s);
  EXPECT_EQ(a.stream.written, "ping\n");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.status, Status::Ok);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.name, "ok");
  EXPECT_EQ(r.message, "");
  EXPECT_EQ(r.line, "ok");
  EXPECT_EQ(r.request, "ping");
  EXPECT_TRUE(r.data.empty());
}

TEST(LineClient, ChecksumIsAppended) {
  Answering a;
  a.reply = [](const std::string&) { return "ok\n"; };
  LineClient client(a.stream, {.checksum = true});
  client.request("move 100 0 300", 1s);
  client.request("ping", 1s);
  EXPECT_EQ(a.stream.written, "move 100 0 300*03\nping*10\n");
  EXPECT_EQ(client.encode_request("status"), "status*14\n");
}

TEST(LineClient, ChecksummedRepliesLoseTheirChecksum) {
  ScriptStream s;
  s.add(with_checksum("status n=7") + "\r\n" + with_checksum("param a=1*3") + "\r\n" +
        with_checksum("error 406 unknown_parameter: 'zz'") + "\r\n");
  LineClient client(s, {.checksum = true});
  const Response r = client.request("get zz", 5s);
  EXPECT_EQ(r.status, Status::UnknownParameter);
  EXPECT_EQ(r.message, "'zz'");
  EXPECT_EQ(r.data, (std::vector<std::string>{"param a=1*3"}));
  EXPECT_EQ(client.last_status()->number("n"), 7.0);
  EXPECT_EQ(client.bad_checksums(), 0u);
}

TEST(LineClient, WithChecksumsOnADamagedLineIsNeverActedOn) {
  ScriptStream s;
  s.add("param a=1*00\nok*05\n");  // both sums wrong
  LineClient client(s, {.checksum = true});
  std::vector<std::string> other;
  client.on_other([&](const std::string& l) { other.push_back(l); });
  try {
    client.request("params", 30ms);
    FAIL() << "took a damaged reply";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.kind(), LinkError::Kind::Timeout);
    EXPECT_NE(std::string(e.what()).find("; 2 line(s) with a wrong checksum discarded"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(client.bad_checksums(), 2u);
  EXPECT_EQ(other, (std::vector<std::string>{"param a=1*00", "ok*05"}));
  // Without checksums on, a line that merely ends like one is kept as it is.
  ScriptStream t;
  t.add("info x*00\nok\n");
  LineClient plain(t);
  EXPECT_EQ(plain.request("info", 5s).data, (std::vector<std::string>{"info x*00"}));
}

TEST(LineClient, ErrorReplyIsTakenApart) {
  Answering a;
  a.reply = [](const std::string&) {
    return "error 201 joint_limit: J3 -33.70 deg outside [-145.00, -35.00] deg\r\n";
  };
  LineClient client(a.stream);
  const Response r = client.request("joints 0 90 -33.7", 1s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, Status::JointLimit);
  EXPECT_EQ(r.code, 201);
  EXPECT_EQ(r.name, "joint_limit");
  EXPECT_EQ(r.message, "J3 -33.70 deg outside [-145.00, -35.00] deg");
  try {
    client.request_ok("joints 0 90 -33.7", 1s);
    FAIL() << "no throw";
  } catch (const LinkError& e) {
    EXPECT_EQ(e.status(), Status::JointLimit);
    EXPECT_EQ(e.kind(), LinkError::Kind::Protocol);
    EXPECT_STREQ(e.what(),
                 "joints 0 90 -33.7: error 201 joint_limit: J3 -33.70 deg outside "
                 "[-145.00, -35.00] deg");
  }
}

TEST(LineClient, DataLinesBelongToTheAnswerInOrder) {
  Answering a;
  a.reply = [](const std::string&) { return "param a=1\r\nparam b=2\ninfo x\rok\n"; };
  LineClient client(a.stream);
  const Response r = client.request("params", 1s);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.data, (std::vector<std::string>{"param a=1", "param b=2", "info x"}));
}

TEST(LineClient, RepliesArriveByteByByte) {
  ScriptStream s;
  const std::string answer = "status q=1,2,3\r\nparam k=1\r\nevent x\r\nok\r\n";
  for (char c : answer) s.add(std::string(1, c));
  LineClient client(s);
  std::vector<std::string> statuses;
  client.on_status([&](const StatusFields& f) { statuses.push_back(f.text("q")); });
  const Response r = client.request("params", 5s);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.data, (std::vector<std::string>{"param k=1"}));
  EXPECT_EQ(statuses, (std::vector<std::string>{"1,2,3"}));
  EXPECT_EQ(client.next_pushed(), "event x");
  // One read per byte; the final LF is still unread when the ok line is complete at its CR.
  EXPECT_EQ(s.reads, static_cast<int>(answer.size()) - 1);
  EXPECT_EQ(s.unread_chunks(), 1u);
}

TEST(LineClient, PushedLinesGoToHandlersWhileWaiting) {
  ScriptStream s;
  s.add("status n=1\nevent rea");
  s.add("dy\nstatus n=2\nparam p=1\nevent motion_complete\nok\nstatus n=3\nevent after\n");
  LineClient client(s);
  std::vector<std::string> statuses, events;
  client.on_status([&](const StatusFields& f) { statuses.push_back(f.text("n")); });
  client.on_event([&](const std::string& line) { events.push_back(line); });
  const Response r = client.request("go", 5s);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.data, (std::vector<std::string>{"param p=1"}));
  // Lines after the reply in the same read are routed too, before request() returns.
  EXPECT_EQ(statuses, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(events,
            (std::vector<std::string>{"event ready", "event motion_complete", "event after"}));
  EXPECT_EQ(client.last_status()->text("n"), "3");
  EXPECT_EQ(client.next_pushed(), std::nullopt);  // the handlers took them
  // Events stay available to wait_event even though a handler saw them.
  EXPECT_EQ(client.wait_event("motion_complete", 1s), "event motion_complete");
  EXPECT_EQ(client.wait_event([](const std::string& l) { return l.find("after") != l.npos; }, 1s),
            "event after");
}

TEST(LineClient, WithoutHandlersPushedLinesAreQueued) {
  ScriptStream s;
  s.add("status n=1\nevent a\nok\n");
  LineClient client(s, {.max_kept = 2});
  client.request("x", 5s);
  EXPECT_EQ(client.next_pushed(), "status n=1");
  EXPECT_EQ(client.next_pushed(), "event a");
  EXPECT_EQ(client.next_pushed(), std::nullopt);
  s.add("status n=2\nstatus n=3\nstatus n=4\n");
  EXPECT_EQ(client.poll(1s), 3u);
  EXPECT_EQ(client.dropped_pushed(), 1u);  // the oldest went
  EXPECT_EQ(client.next_pushed(), "status n=3");
  EXPECT_EQ(client.next_pushed(), "status n=4");
}

TEST(LineClient, LinesThatFitNowhereGoToOther) {
  ScriptStream s;
  s.add("ok\nparam stray=1\n=0.00 t=1\nnoise\n");
  LineClient client(s);
  std::vector<std::string> other;
  client.on_other([&](const std::string& l) { other.push_back(l); });
  EXPECT_EQ(client.poll(1s), 4u);
  EXPECT_EQ(other, (std::vector<std::string>{"ok", "param stray=1", "=0.00 t=1", "noise"}));
  EXPECT_EQ(client.unexpected_lines(), 4u);
  s.add("garbage\nok\n");
  EXPECT_TRUE(client.request("ping", 1s).ok);  // an unknown line during a request is skipped
  EXPECT_EQ(other.back(), "garbage");
}

// The LinkError that `f` throws.
template <typename F>
LinkError error_of(F f) {
  try {
    f();
  } catch (const LinkError& e) {
    return e;
  }
  ADD_FAILURE() << "no LinkError";
  return LinkError(LinkError::Kind::Io, "none");
}

TEST(LineClient, TimeoutNamesTheRequestThePortAndTheWait) {
  ScriptStream s;
  LineClient client(s);
  const LinkError e = error_of([&] { client.request("move 1 2 3", 50ms); });
  EXPECT_EQ(e.kind(), LinkError::Kind::Timeout);
  EXPECT_EQ(e.status(), k_link_error);
  EXPECT_STREQ(e.what(), "no reply to 'move 1 2 3' from script within 0.050 s");
  EXPECT_EQ(client.owed_replies(), 1u);
}

TEST(LineClient, TheLateReplyOfATimedOutRequestIsNotTakenForTheNext) {
  ScriptStream s;
  LineClient client(s);
  error_of([&] { client.request("params", 20ms); });
  error_of([&] { client.request("slow", 20ms); });
  const LinkError third = error_of([&] { client.request("third", 20ms); });
  EXPECT_NE(std::string(third.what()).find("2 earlier request(s) had not been answered"),
            std::string::npos)
      << third.what();
  EXPECT_EQ(client.owed_replies(), 3u);
  // The late answers (with their data), then the answer to "ping".
  s.add("param a=1\nok\nerror 300 infeasible: x\nok\nparam mine=1\nok pong\n");
  const Response r = client.request("ping", 5s);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.message, "pong");
  EXPECT_EQ(r.data, (std::vector<std::string>{"param mine=1"}));
  EXPECT_EQ(client.owed_replies(), 0u);
  EXPECT_EQ(client.stale_discarded(), 4u);
}

TEST(LineClient, ARestartDuringARequestFailsItAndCancelsOwedReplies) {
  ScriptStream s;
  LineClient client(s);
  error_of([&] { client.request("a", 20ms); });
  EXPECT_EQ(client.owed_replies(), 1u);
  s.add("event boot tendril 0.1\n");
  const LinkError e = error_of([&] { client.request("b", 5s); });
  EXPECT_EQ(e.kind(), LinkError::Kind::Protocol);
  EXPECT_STREQ(e.what(),
               "the controller on script restarted (event boot) while 'b' waited for its reply");
  EXPECT_EQ(client.owed_replies(), 0u);
  s.add("ok\n");
  EXPECT_TRUE(client.request("c", 5s).ok);
}

TEST(LineClient, OverLongLinesAreCountedAndNamedOnTimeout) {
  ScriptStream s;
  s.add("info " + std::string(100, 'x') + "\n");
  LineClient client(s, {.max_line = 64});
  const LinkError e = error_of([&] { client.request("info", 30ms); });
  EXPECT_NE(std::string(e.what()).find("1 over-long line(s) discarded"), std::string::npos)
      << e.what();
  EXPECT_EQ(client.overlong_lines(), 1u);
}

TEST(LineClient, RequestsTheControllerWouldMangleAreRefused) {
  ScriptStream s;
  LineClient client(s);
  const auto refused = [&](std::string_view line, Status status, const char* text) {
    const LinkError e = error_of([&] { client.request(line, 1s); });
    EXPECT_EQ(e.kind(), LinkError::Kind::Refused) << line;
    EXPECT_EQ(e.status(), status) << line;
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  };
  refused("", Status::InvalidArgument, "is empty");
  refused("help ?", Status::InvalidArgument, "real-time byte 0x3F");
  refused("stop!", Status::InvalidArgument, "real-time byte 0x21");
  refused("a~b", Status::InvalidArgument, "real-time byte 0x7E");
  refused(std::string_view("a\x18", 2), Status::InvalidArgument, "real-time byte 0x18");
  refused("two\nlines", Status::InvalidArgument, "line break");
  refused("cr\r", Status::InvalidArgument, "line break");
  refused(std::string_view("nul\0", 4), Status::InvalidArgument, "control character 0x00");
  EXPECT_STREQ(error_of([&] { client.request(std::string_view("nul\0", 4), 1s); }).what(),
               "request 'nul\\x00' contains the control character 0x00");
  refused("del\x7F", Status::InvalidArgument, "control character 0x7F");
  refused(std::string(97, 'a'), Status::LineTooLong,
          "97 characters long; the controller takes at most 96");
  EXPECT_EQ(s.written, "");  // none of them was sent
  EXPECT_NO_THROW(client.check_request(std::string(96, 'a')));
  EXPECT_NO_THROW(client.check_request("move 1*2"));  // '*' is only special with checksums

  LineClient summed(s, {.checksum = true});
  EXPECT_NO_THROW(summed.check_request(std::string(93, 'a')));
  const LinkError e = error_of([&] { summed.check_request(std::string(94, 'a')); });
  EXPECT_EQ(e.status(), Status::LineTooLong);
  const LinkError star = error_of([&] { summed.check_request("move 1*2"); });
  EXPECT_NE(std::string(star.what()).find("separates the checksum"), std::string::npos);
}

TEST(LineClient, RealTimeBytesGoOutAlone) {
  ScriptStream s;
  LineClient client(s);
  client.send_realtime('!');
  client.send_realtime('~');
  client.send_realtime(0x18);
  EXPECT_EQ(s.written, "!~\x18");
  const LinkError e = error_of([&] { client.send_realtime('a'); });
  EXPECT_EQ(e.status(), Status::InvalidArgument);
  EXPECT_STREQ(e.what(), "byte 0x61 is not a real-time command ('?', '!', '~' or 0x18)");
}

TEST(LineClient, QueryStatusSendsAQuestionMarkAndReturnsTheReport) {
  Answering a;
  a.stream.on_write = [&](const std::string& block) {
    if (block == "?") a.stream.add("status state=idle q=1,2,3\n");
  };
  LineClient client(a.stream);
  const StatusFields f = client.query_status(5s);
  EXPECT_EQ(a.stream.written, "?");
  EXPECT_EQ(f.numbers("q"), (std::vector<double>{1, 2, 3}));
  a.stream.on_write = nullptr;
  const LinkError e = error_of([&] { client.query_status(20ms); });
  EXPECT_STREQ(e.what(), "no status line from script within 0.020 s of the status query '?'");
}

TEST(LineClient, WaitEventSeesEventsFromBeforeAndThrowsOnAlarm) {
  ScriptStream s;
  s.add("ok\nevent other\nevent motion_complete\n");
  LineClient client(s);
  client.request("go", 5s);
  EXPECT_EQ(client.wait_event("motion_complete", 1s), "event motion_complete");
  const LinkError timeout = error_of([&] { client.wait_event("motion_complete", 20ms); });
  EXPECT_EQ(timeout.kind(), LinkError::Kind::Timeout);
  EXPECT_STREQ(timeout.what(), "no 'event motion_complete' from script within 0.020 s");
  s.add("event alarm 512 following_error: J2 lags 5.00 deg\n");
  const LinkError alarm = error_of([&] { client.wait_event("motion_complete", 5s); });
  EXPECT_EQ(alarm.status(), Status::FollowingError);
  EXPECT_STREQ(alarm.what(),
               "alarm on script while waiting for 'event motion_complete': event alarm 512 "
               "following_error: J2 lags 5.00 deg");
  EXPECT_EQ(client.wait_event("other", 1s), "event other");  // still kept
  s.add("event x\n");
  client.poll(1s);
  client.clear_events();
  error_of([&] { client.wait_event("x", 10ms); });
}

TEST(LineClient, HandlersMayNotMakeRequests) {
  ScriptStream s;
  s.add("status n=1\nok\n");
  LineClient client(s);
  std::string inner;
  client.on_status([&](const StatusFields&) {
    try {
      client.request("nested", 1s);
    } catch (const LinkError& e) {
      inner = e.what();
    }
    client.send_realtime('!');  // this is allowed
  });
  EXPECT_TRUE(client.request("outer", 5s).ok);
  EXPECT_EQ(inner, "request 'nested' made from inside a line handler");
  EXPECT_EQ(s.written, "outer\n!");
}

}  // namespace
}  // namespace tendril::link
