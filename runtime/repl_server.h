// repl_server.h — The attach socket: REPL clients talk to a running engine through it.
//
// A Unix socket created with mode 0600 (only the engine's user may attach), or, only when
// asked for explicitly, a TCP socket on which a client must first present a token, within
// 2 s of connecting (up to 16 peers may be pending; a new one displaces the oldest, so
// half-open peers never lock the operator out; max_clients counts authenticated ones). One
// I/O thread moves bytes; requests are queued, and the engine thread answers them
// between ticks (Serve), so input is evaluated where the mission lives and the tick loop
// never waits for a client.
//
// Wire format, both ways: one letter, a space, the payload's length in decimal, a newline,
// the payload.
//   client: A token (TCP, first), E chunk (evaluate), C word (complete)
//   engine: O output (ok), R output (error), I (incomplete: send more lines),
//           L candidates (newline-separated), X message (refused; the connection closes)
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace uavm::runtime {

class ReplEvaluator;

struct ReplFrame {
  char kind = 0;
  std::string payload;
};

// Appends a frame to `out`.
void EncodeFrame(char kind, const std::string& payload, std::string* out);
// Takes one complete frame off the front of `buffer`; nullopt when more bytes are needed.
// Sets *bad on a malformed header or a payload over `max_payload`.
std::optional<ReplFrame> DecodeFrame(std::string* buffer, std::size_t max_payload, bool* bad);

struct ReplListenOptions {
  std::string unix_path;          // a Unix socket here (mode 0600), or
  std::string tcp_address;        // HOST:PORT (TCP, token required)
  std::string token;              // the TCP token (>= 16 characters)
  int max_clients = 4;
};

class ReplServer {
 public:
  ReplServer() = default;
  ~ReplServer();
  ReplServer(const ReplServer&) = delete;
  ReplServer& operator=(const ReplServer&) = delete;

  // Binds and starts the I/O thread. False with the reason when the socket cannot be made.
  bool Listen(const ReplListenOptions& options, std::string* error);
  // Answers queued requests with `evaluator` until `budget_s` of wall time has passed
  // (at least one when any is queued). Call from the engine thread between ticks.
  int Serve(ReplEvaluator* evaluator, double budget_s);
  // Where clients attach (the Unix path, or HOST:PORT with the port actually bound).
  const std::string& address() const { return address_; }
  int clients() const { return clients_.load(); }
  void Stop();

 private:
  struct Request {
    int client;
    ReplFrame frame;
  };
  void Run();
  void Reply(int client, char kind, const std::string& payload);

  ReplListenOptions options_;
  std::string address_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: replies waiting to be written, or stop
  std::thread io_;
  std::atomic<bool> stop_{false};
  std::atomic<int> clients_{0};
  std::mutex mutex_;
  std::deque<Request> requests_;
  std::map<int, std::string> outgoing_;  // client fd -> bytes to write
};

}  // namespace uavm::runtime
