// repl_server.cc — Unix / TCP attach socket and the request queue (see repl_server.h).
#include "runtime/repl_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "runtime/repl_evaluator.h"

namespace uavm::runtime {

namespace {

constexpr std::size_t kMaxPayload = 1 << 20;
// A TCP peer has this long to present its token: a half-open or silent peer is dropped,
// never holding a place the operator needs.
constexpr std::chrono::milliseconds kAuthTimeout{2000};
constexpr int kMaxPending = 16;  // peers not yet authenticated; the oldest goes for a new one
constexpr std::size_t kMaxOutgoing = 8u << 20;  // a client that does not read is dropped

bool SameToken(const std::string& a, const std::string& b) {
  // Length is not secret; the bytes are compared without an early exit.
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

void EncodeFrame(char kind, const std::string& payload, std::string* out) {
  *out += kind;
  *out += ' ';
  *out += std::to_string(payload.size());
  *out += '\n';
  *out += payload;
}

std::optional<ReplFrame> DecodeFrame(std::string* buffer, std::size_t max_payload, bool* bad) {
  *bad = false;
  const std::size_t nl = buffer->find('\n');
  if (nl == std::string::npos) {
    if (buffer->size() > 32) *bad = true;  // a header is at most "K 1048576"
    return std::nullopt;
  }
  if (nl < 3 || (*buffer)[1] != ' ') {
    *bad = true;
    return std::nullopt;
  }
  std::size_t length = 0;
  for (std::size_t i = 2; i < nl; ++i) {
    const char c = (*buffer)[i];
    if (c < '0' || c > '9' || length > max_payload) {
      *bad = true;
      return std::nullopt;
    }
    length = length * 10 + static_cast<std::size_t>(c - '0');
  }
  if (length > max_payload) {
    *bad = true;
    return std::nullopt;
  }
  if (buffer->size() < nl + 1 + length) return std::nullopt;
  ReplFrame f;
  f.kind = (*buffer)[0];
  f.payload = buffer->substr(nl + 1, length);
  buffer->erase(0, nl + 1 + length);
  return f;
}

ReplServer::~ReplServer() { Stop(); }

bool ReplServer::Listen(const ReplListenOptions& options, std::string* error) {
  options_ = options;
  if (!options.unix_path.empty()) {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (options.unix_path.size() >= sizeof addr.sun_path) {
      *error = "socket path too long: " + options.unix_path;
      return false;
    }
    std::strcpy(addr.sun_path, options.unix_path.c_str());
    listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    // Created 0600 from the start (no window in which others could connect).
    const mode_t old = umask(0177);
    const int rc = bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    umask(old);
    if (rc != 0) {
      *error = "cannot bind " + options.unix_path + ": " + std::strerror(errno);
      close(listen_fd_);
      listen_fd_ = -1;
      return false;
    }
    address_ = options.unix_path;
  } else {
    if (options.token.size() < 16) {
      *error = "a TCP attach socket needs a token of at least 16 characters";
      return false;
    }
    const std::size_t colon = options.tcp_address.rfind(':');
    if (colon == std::string::npos) {
      *error = "--listen needs HOST:PORT, got '" + options.tcp_address + "'";
      return false;
    }
    const std::string host = options.tcp_address.substr(0, colon), port = options.tcp_address.substr(colon + 1);
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    if (getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || !res) {
      *error = "cannot resolve '" + options.tcp_address + "'";
      return false;
    }
    listen_fd_ = socket(res->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    const int rc = bind(listen_fd_, res->ai_addr, res->ai_addrlen);
    freeaddrinfo(res);
    if (rc != 0) {
      *error = "cannot bind " + options.tcp_address + ": " + std::strerror(errno);
      close(listen_fd_);
      listen_fd_ = -1;
      return false;
    }
    sockaddr_storage bound{};
    socklen_t len = sizeof bound;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len);
    const int p = bound.ss_family == AF_INET ? ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port)
                                             : ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port);
    address_ = host + ":" + std::to_string(p);
  }
  if (listen(listen_fd_, 64) != 0) {  // room for peers that connect and say nothing (they are timed out)
    *error = std::string("listen: ") + std::strerror(errno);
    return false;
  }
  SetNonBlocking(listen_fd_);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  io_ = std::thread([this] { Run(); });
  return true;
}

void ReplServer::Stop() {
  if (!io_.joinable()) return;
  stop_ = true;
  const std::uint64_t one = 1;
  (void)!write(wake_fd_, &one, sizeof one);
  io_.join();
  close(wake_fd_);
  close(listen_fd_);
  if (!options_.unix_path.empty()) unlink(options_.unix_path.c_str());
}

void ReplServer::Reply(int client, char kind, const std::string& payload) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EncodeFrame(kind, payload, &outgoing_[client]);
  }
  const std::uint64_t one = 1;
  (void)!write(wake_fd_, &one, sizeof one);
}

int ReplServer::Serve(ReplEvaluator* evaluator, double budget_s) {
  const auto start = std::chrono::steady_clock::now();
  int served = 0;
  for (;;) {
    Request r;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (requests_.empty()) break;
      r = std::move(requests_.front());
      requests_.pop_front();
    }
    if (r.frame.kind == 'E') {
      const ReplResult res = evaluator->Evaluate(r.frame.payload);
      Reply(r.client, res.status == ReplResult::Status::kOk ? 'O' : res.status == ReplResult::Status::kError ? 'R' : 'I',
            res.output);
    } else {
      std::string list;
      for (const auto& c : evaluator->Complete(r.frame.payload)) list += c + "\n";
      Reply(r.client, 'L', list);
    }
    ++served;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= budget_s) break;
  }
  return served;
}

void ReplServer::Run() {
  struct Client {
    int fd;
    std::string in, out;
    bool authenticated;
    std::chrono::steady_clock::time_point since;  // accepted at
  };
  std::map<int, Client> clients;  // by id
  int next_id = 1;
  const bool tcp = options_.unix_path.empty();
  auto drop = [&](int id) {
    close(clients[id].fd);
    clients.erase(id);
    clients_ = static_cast<int>(clients.size());
  };
  auto refuse = [](int fd, const char* why) {
    std::string refusal;
    EncodeFrame('X', why, &refusal);
    (void)!send(fd, refusal.data(), refusal.size(), MSG_NOSIGNAL);
  };
  auto count = [&](bool authenticated) {
    int n = 0;
    for (const auto& [id, c] : clients) n += c.authenticated == authenticated;
    return n;
  };
  while (!stop_) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& [id, bytes] : outgoing_) {
        auto it = clients.find(id);
        if (it != clients.end()) it->second.out += bytes;
      }
      outgoing_.clear();
    }
    std::vector<pollfd> fds = {{listen_fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    std::vector<int> ids;
    for (auto& [id, c] : clients) {
      fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
      ids.push_back(id);
    }
    if (poll(fds.data(), fds.size(), 200) < 0 && errno != EINTR) break;
    // Peers past their time to authenticate, and peers that do not read their replies.
    const auto now = std::chrono::steady_clock::now();
    std::vector<int> late;
    for (const auto& [id, c] : clients)
      if ((!c.authenticated && now - c.since > kAuthTimeout) || c.out.size() > kMaxOutgoing) late.push_back(id);
    for (const int id : late) {
      refuse(clients[id].fd, clients[id].authenticated ? "replies not read" : "no token within 2 s");
      drop(id);
    }
    if (fds[1].revents & POLLIN) {
      std::uint64_t n;
      (void)!read(wake_fd_, &n, sizeof n);
    }
    if (fds[0].revents & POLLIN) {
      const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd >= 0) {
        if (count(true) >= options_.max_clients) {
          refuse(fd, "too many clients attached");
          close(fd);
        } else {
          if (tcp && count(false) >= kMaxPending) {  // the oldest pending peer makes room
            for (const auto& [id, c] : clients)
              if (!c.authenticated) {
                refuse(c.fd, "no token in time");
                drop(id);
                break;
              }
          }
          clients[next_id++] = Client{fd, "", "", !tcp, std::chrono::steady_clock::now()};
          clients_ = static_cast<int>(clients.size());
        }
      }
    }
    for (std::size_t k = 2; k < fds.size(); ++k) {
      const int id = ids[k - 2];
      if (!clients.count(id)) continue;  // dropped above
      Client& c = clients[id];
      bool closed = false;
      if (fds[k].revents & POLLOUT) {
        const ssize_t n = send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL);
        if (n > 0) c.out.erase(0, static_cast<std::size_t>(n));
        else if (n < 0 && errno != EAGAIN) closed = true;
      }
      if (!closed && (fds[k].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buf[4096];
        const ssize_t n = read(c.fd, buf, sizeof buf);
        if (n <= 0) {
          closed = n == 0 || errno != EAGAIN;
        } else {
          c.in.append(buf, static_cast<std::size_t>(n));
          bool bad = false;
          while (auto f = DecodeFrame(&c.in, kMaxPayload, &bad)) {
            if (!c.authenticated) {
              if (f->kind == 'A' && SameToken(f->payload, options_.token)) {
                if (count(true) >= options_.max_clients) {
                  refuse(c.fd, "too many clients attached");
                  closed = true;
                  break;
                }
                c.authenticated = true;
                continue;
              }
              std::string refusal;
              EncodeFrame('X', "token refused", &refusal);
              (void)!send(c.fd, refusal.data(), refusal.size(), MSG_NOSIGNAL);
              closed = true;
              break;
            }
            if (f->kind == 'A') continue;  // a token on a Unix socket is harmless
            if (f->kind != 'E' && f->kind != 'C') {
              bad = true;
              break;
            }
            std::lock_guard<std::mutex> lock(mutex_);
            requests_.push_back({id, std::move(*f)});
          }
          if (bad) {
            std::string refusal;
            EncodeFrame('X', "malformed request", &refusal);
            (void)!send(c.fd, refusal.data(), refusal.size(), MSG_NOSIGNAL);
            closed = true;
          }
        }
      }
      if (closed) drop(id);
    }
  }
  for (auto& [id, c] : clients) close(c.fd);
  clients.clear();
  clients_ = 0;
}

}  // namespace uavm::runtime
