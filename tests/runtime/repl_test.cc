// repl_test.cc — The REPL: evaluation in the mission's state, the attach socket, pacing.
#include <gtest/gtest.h>
#include <lua5.4/lua.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include "runtime/engine_loop.h"
#include "runtime/repl_evaluator.h"
#include "runtime/repl_server.h"
#include "runtime/tick_clock.h"

namespace uavm::runtime {
namespace {

// Named per process: ctest runs this binary's tests in parallel processes, and one
// rewriting the file while another loads it made the load see half a file.
std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kMission = R"(
local M = { requests = {}, ticks = 0 }
function M.request(what, n) M.requests[#M.requests + 1] = what; return "ok " .. what end
function M.state() return "holding" end
function M.tick(ctx, cmd) M.ticks = M.ticks + 1; cmd:hover() end
return M
)";

struct Fixture {
  Fixture() {
    EngineLoopConfig c;
    c.mission = Write("repl_mission.lua", kMission);
    loop = std::make_unique<EngineLoop>(c);
    TickInput u;
    u.pose.position = {1, 2, 3};
    std::string error;
    EXPECT_TRUE(loop->Start(u, &error)) << error;
    loop->Tick(u);
    repl = std::make_unique<ReplEvaluator>(loop.get());
  }
  std::unique_ptr<EngineLoop> loop;
  std::unique_ptr<ReplEvaluator> repl;
};

TEST(ReplEvaluator, ExpressionsStatementsAndIncompleteInput) {
  Fixture f;
  EXPECT_EQ(f.repl->Evaluate("1 + 2").output, "3\n");
  EXPECT_EQ(f.repl->Evaluate("ctx.pose.z").output, "3\n");
  EXPECT_EQ(f.repl->Evaluate("mission.ticks").output, "1\n");
  EXPECT_EQ(f.repl->Evaluate("x = 40").output, "");
  EXPECT_EQ(f.repl->Evaluate("x + 2, 'a'").output, "42\t\"a\"\n");  // prompt globals persist
  EXPECT_EQ(f.repl->Evaluate("for i = 1, 2 do").status, ReplResult::Status::kIncomplete);
  const ReplResult loop = f.repl->Evaluate("for i = 1, 2 do\n print(i)\nend");
  EXPECT_EQ(loop.status, ReplResult::Status::kOk);
  EXPECT_EQ(loop.output, "1\n2\n");
  const ReplResult bad = f.repl->Evaluate("1 +* 2");
  EXPECT_EQ(bad.status, ReplResult::Status::kError);
  EXPECT_NE(bad.output.find("repl:1:"), std::string::npos) << bad.output;
  // The prompt's globals do not leak into the mission's.
  lua_State* L = f.loop->host().sandbox().L();
  lua_getglobal(L, "x");
  EXPECT_TRUE(lua_isnil(L, -1));
  lua_pop(L, 1);
}

TEST(ReplEvaluator, ErrorsAndRunawayLoopsLeaveTheEngineTicking) {
  Fixture f;
  const ReplResult e = f.repl->Evaluate("error('boom')");
  EXPECT_EQ(e.status, ReplResult::Status::kError);
  EXPECT_NE(e.output.find("repl:1: boom"), std::string::npos);
  EXPECT_NE(e.output.find("traceback"), std::string::npos);
  const ReplResult spin = f.repl->Evaluate("while true do end");
  EXPECT_EQ(spin.status, ReplResult::Status::kError);
  EXPECT_NE(spin.output.find("CPU budget"), std::string::npos) << spin.output;
  TickInput u;
  u.t = 0.04;
  EXPECT_EQ(f.loop->Tick(u).kind, MissionCommand::Kind::kHover);
  EXPECT_EQ(f.repl->Evaluate("mission.ticks").output, "2\n");
  EXPECT_EQ(f.loop->host().errors(), 0);  // the prompt's errors are not the mission's
}

TEST(ReplEvaluator, RequestsStatusAndPrettyPrinting) {
  Fixture f;
  EXPECT_EQ(f.repl->Evaluate("request('cancel')").output, "\"ok cancel\"\n");
  EXPECT_EQ(f.repl->Evaluate("mission.requests[1]").output, "\"cancel\"\n");
  const std::string status = f.repl->Evaluate("status()").output;
  EXPECT_NE(status.find("state = \"holding\""), std::string::npos) << status;
  EXPECT_NE(status.find("errors = 0"), std::string::npos) << status;
  EXPECT_EQ(f.repl->Evaluate("{1, 2, b = true, a = 'x'}").output, "{ 1, 2, a = \"x\", b = true }\n");
  EXPECT_EQ(f.repl->Evaluate("local t = {}; t.self = t; return t").output, "{ self = <cycle> }\n");
  EXPECT_EQ(f.repl->Evaluate("{{{{1}}}}").output, "{ { { {...} } } }\n");
  EXPECT_NE(f.repl->Evaluate("uavm.WallFollower({})").output.find("WallFollower"), std::string::npos);
}

TEST(ReplEvaluator, CompletesNamesWithoutRunningCode) {
  Fixture f;
  auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  EXPECT_TRUE(has(f.repl->Complete("ctx.po"), "ctx.pose"));
  EXPECT_TRUE(has(f.repl->Complete("ctx.pose."), "ctx.pose.yaw"));
  EXPECT_TRUE(has(f.repl->Complete("uavm.Wall"), "uavm.WallFollower"));
  EXPECT_TRUE(has(f.repl->Complete("mission.req"), "mission.request"));
  EXPECT_TRUE(has(f.repl->Complete("stat"), "status"));
  EXPECT_TRUE(has(f.repl->Complete("str"), "string"));
  EXPECT_TRUE(has(f.repl->Complete("string.for"), "string.format"));
  f.repl->Evaluate("w = uavm.WallFollower({})");
  EXPECT_TRUE(has(f.repl->Complete("w:fol"), "w:follow"));
  EXPECT_TRUE(f.repl->Complete("nothing.here.").empty());
}

TEST(ReplFrames, DecodeRefusesMalformedHeaders) {
  std::string buf;
  EncodeFrame('E', "1+1", &buf);
  EncodeFrame('C', "", &buf);
  bool bad = false;
  auto a = DecodeFrame(&buf, 100, &bad);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, 'E');
  EXPECT_EQ(a->payload, "1+1");
  auto b = DecodeFrame(&buf, 100, &bad);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->payload, "");
  EXPECT_TRUE(buf.empty());
  std::string partial = "E 10\nabc";
  EXPECT_FALSE(DecodeFrame(&partial, 100, &bad));
  EXPECT_FALSE(bad);
  for (std::string junk : {"E x\n", "Ex3\nabc", "E 999\n", "E 12345678901234567890123456789012345"}) {
    EXPECT_FALSE(DecodeFrame(&junk, 100, &bad));
    EXPECT_TRUE(bad) << junk;
  }
}

// A minimal client: sends frames, reads one reply.
struct RawClient {
  int fd = -1;
  std::string in;
  bool ConnectUnix(const std::string& path) {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, path.c_str());
    fd = socket(AF_UNIX, SOCK_STREAM, 0);
    return connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  void Send(char kind, const std::string& payload) {
    std::string out;
    EncodeFrame(kind, payload, &out);
    ASSERT_EQ(write(fd, out.data(), out.size()), static_cast<ssize_t>(out.size()));
  }
  // Reads a reply while `serve` answers requests (the engine thread's part).
  std::optional<ReplFrame> Read(const std::function<void()>& serve) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
      bool bad = false;
      if (auto f = DecodeFrame(&in, 1 << 20, &bad)) return f;
      if (bad) return std::nullopt;
      serve();
      char buf[4096];
      const ssize_t n = recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0) return std::nullopt;
      if (n > 0) in.append(buf, static_cast<std::size_t>(n));
      else std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::nullopt;
  }
  ~RawClient() {
    if (fd >= 0) close(fd);
  }
};

TEST(ReplServer, UnixSocketIsPrivateAndAnswersBetweenTicks) {
  Fixture f;
  ReplServer server;
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_repl_test.sock";
  unlink(path.c_str());
  ReplListenOptions o;
  o.unix_path = path;
  std::string error;
  ASSERT_TRUE(server.Listen(o, &error)) << error;
  struct stat st;
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  RawClient c;
  ASSERT_TRUE(c.ConnectUnix(path));
  auto serve = [&] { server.Serve(f.repl.get(), 0.005); };
  c.Send('E', "ctx.pose.x + 1");
  auto r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'O');
  EXPECT_EQ(r->payload, "2\n");
  c.Send('E', "if true then");
  r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'I');
  c.Send('E', "error('x')");
  r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'R');
  c.Send('C', "ctx.win");
  r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'L');
  EXPECT_EQ(r->payload, "ctx.windows\n");
  c.Send('Q', "what");  // unknown request kinds close the connection
  r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'X');
  server.Stop();
  EXPECT_NE(stat(path.c_str(), &st), 0);  // the socket file is removed
}

TEST(ReplServer, TcpNeedsTheToken) {
  Fixture f;
  ReplServer server;
  ReplListenOptions o;
  o.tcp_address = "127.0.0.1:0";
  std::string error;
  EXPECT_FALSE(server.Listen(o, &error));  // no token
  EXPECT_NE(error.find("token"), std::string::npos);
  o.token = "0123456789abcdef-token";
  ASSERT_TRUE(server.Listen(o, &error)) << error;
  const std::string port = server.address().substr(server.address().rfind(':') + 1);
  auto connect_tcp = [&](RawClient* c) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(std::stoi(port)));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    c->fd = socket(AF_INET, SOCK_STREAM, 0);
    return connect(c->fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  };
  auto serve = [&] { server.Serve(f.repl.get(), 0.005); };
  {
    RawClient c;
    ASSERT_TRUE(connect_tcp(&c));
    c.Send('E', "1");  // no token first
    auto r = c.Read(serve);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->kind, 'X');
  }
  {
    RawClient c;
    ASSERT_TRUE(connect_tcp(&c));
    c.Send('A', "0123456789abcdef-tokem");
    c.Send('E', "1");
    auto r = c.Read(serve);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->kind, 'X');
  }
  RawClient c;
  ASSERT_TRUE(connect_tcp(&c));
  c.Send('A', o.token);
  c.Send('E', "6 * 7");
  auto r = c.Read(serve);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, 'O');
  EXPECT_EQ(r->payload, "42\n");
}

TEST(TickClock, DeadlinesComeFromTheStartAndOverrunsSkip) {
  double now = 100.0;
  std::vector<double> slept;
  TickClock clock(0.02, 1.0, [&] { return now; }, [&](double t) { slept.push_back(t); now = t; });
  // Ticks that take varying time still land on start + k * period.
  for (double work : {0.001, 0.015, 0.0}) {
    now += work;
    EXPECT_EQ(clock.WaitNext(), 0);
  }
  ASSERT_EQ(slept.size(), 3u);
  EXPECT_NEAR(slept[0], 100.02, 1e-12);
  EXPECT_NEAR(slept[1], 100.04, 1e-12);
  EXPECT_NEAR(slept[2], 100.06, 1e-12);
  // A 75 ms tick: deadlines 0.08, 0.10 and 0.12 are missed, the next is 0.14.
  now += 0.075;
  EXPECT_EQ(clock.WaitNext(), 3);
  EXPECT_NEAR(slept.back(), 100.14, 1e-9);
  EXPECT_EQ(clock.missed(), 3);
  // Faster than real time: the period shrinks by the speed.
  double t2 = 0;
  TickClock fast(0.02, 10.0, [&] { return t2; }, [&](double t) { t2 = t; });
  fast.WaitNext();
  EXPECT_NEAR(t2, 0.002, 1e-12);
}

}  // namespace
}  // namespace uavm::runtime
