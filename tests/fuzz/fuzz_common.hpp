#pragma once
// Shared pieces of the fuzz targets (tests/fuzz/targets/*.cpp). Each target defines
// LLVMFuzzerTestOneInput; under libFuzzer (PUSHGRASP_FUZZ, clang) it is fuzzed, in the normal
// build replay_main.cpp replays the corpus and the regression inputs through it as a ctest test.
//
// The contract checked: bad input is refused with an exception derived from std::exception
// (the services' Bus and the CLIs' guardedMain turn those into a warning or "error: ..."), never
// a crash, a sanitizer report, an unbounded allocation or a hang.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

namespace pushgrasp::fuzz {

/// A file path private to this process (the loaders take paths): the input is written there.
inline const std::filesystem::path& scratchFile(const char* ext) {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("pushgrasp-fuzz-" + std::to_string(::getpid()) + ext);
  return p;
}

inline const std::filesystem::path& writeScratch(const std::uint8_t* data, std::size_t size, const char* ext) {
  const std::filesystem::path& p = scratchFile(ext);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return p;
}

/// Removes the scratch file when the process ends.
struct ScratchCleanup {
  const char* ext;
  ~ScratchCleanup() {
    std::error_code ec;
    std::filesystem::remove(scratchFile(ext), ec);
  }
};

/// An LCM decode as the Bus (and the file loaders) do it: the whole buffer must be one message,
/// and an exception from the generated decoder is a refusal. (lcm-gen's string decoders do not
/// check a length <= 0 and throw std::length_error from std::string::assign: found by these
/// targets, see tests/fuzz/regressions/msg_*; the Bus counts such a message as rejected.)
template <class Msg>
bool decodeAll(Msg& msg, const std::uint8_t* data, std::size_t size) {
  if (size > 64u * 1024 * 1024) return false;
  const int n = static_cast<int>(size);
  try {
    return msg.decode(data, 0, n) == n;
  } catch (const std::exception&) {
    return false;
  }
}

/// After a successful decode the message must encode again (what a service does when it
/// republishes or saves it). Not checked: the encoded size may be smaller than getEncodedSize()
/// when a string holds a NUL byte (lcm-gen encodes strings up to the first NUL).
template <class Msg>
void reencode(const Msg& msg) {
  const int n = msg.getEncodedSize();
  if (n < 0) std::abort();
  std::string buf(static_cast<std::size_t>(n), '\0');
  if (msg.encode(buf.data(), 0, n) < 0) std::abort();
}

}  // namespace pushgrasp::fuzz
