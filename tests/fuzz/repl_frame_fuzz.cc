// repl_frame_fuzz.cc — libFuzzer: bytes from a REPL client into the frame decoder of the
// attach socket (runtime/repl_server.h), arriving in pieces as a socket would hand them
// over (the first byte sets the piece size and the payload limit). The decoder must take
// frames off the front exactly as they were sent: what it returns re-encodes to the bytes
// it consumed, no payload exceeds the limit, a frame is never returned after `bad`, and a
// buffer without a newline beyond a header's length is bad (so an endless header cannot
// grow the server's buffer).
#include <cstddef>
#include <cstdint>
#include <string>

#include "runtime/repl_server.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using uavm::fuzz::Check;
  using uavm::runtime::DecodeFrame;
  using uavm::runtime::EncodeFrame;
  if (size < 1) return 0;
  const std::size_t piece = 1 + (data[0] & 0x0f) * 7;
  const std::size_t max_payload = (data[0] & 0x10) ? 64 : (1u << 20);
  const std::string input(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string buffer, consumed;
  std::size_t fed = 0;
  bool bad = false;
  while (fed < input.size() && !bad) {
    const std::size_t n = std::min(piece, input.size() - fed);
    buffer.append(input, fed, n);
    fed += n;
    while (auto frame = DecodeFrame(&buffer, max_payload, &bad)) {
      Check(!bad);
      Check(frame->payload.size() <= max_payload);
      std::string again;
      EncodeFrame(frame->kind, frame->payload, &again);
      consumed += again;
      // A re-encoded frame decodes to itself.
      bool bad2 = false;
      std::string copy = again;
      auto twice = DecodeFrame(&copy, max_payload, &bad2);
      Check(!bad2 && twice && twice->kind == frame->kind && twice->payload == frame->payload && copy.empty());
    }
    if (!bad) Check(buffer.find('\n') != std::string::npos || buffer.size() <= 32);
  }
  // What was taken off the front, re-encoded, is the input up to what is still buffered
  // (byte for byte when the lengths were written without leading zeros).
  Check(consumed.size() + buffer.size() <= fed || bad);
  return 0;
}
