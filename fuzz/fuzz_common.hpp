// iaco3d fuzzing — helpers shared by the libFuzzer harnesses of fuzz/.
//
// The contract every harness checks: for any input bytes the code under test returns normally or
// throws iaco3d::InvalidInput / iaco3d::MapError (tier 1 of the error model) with a message that
// is printable text. Any other exception, a crash, a sanitizer report, a hang (libFuzzer -timeout)
// or an allocation beyond libFuzzer's -rss_limit_mb / -malloc_limit_mb is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "iaco3d/core/types.hpp"

namespace iaco3d::fuzz {

/// Stops the fuzzer with a message (libFuzzer then saves the input as crash-*).
[[noreturn]] inline void violated(const std::string& what) {
  std::fprintf(stderr, "\niaco3d fuzz invariant violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) violated(what);
}

/// A bad-input message must be text a user can read: no control bytes besides newline and tab
/// (raw bytes of a damaged file are not echoed). IACO3D_FUZZ_RAW_MESSAGES=1 turns this check
/// off, to look for other findings while a message fix is pending (never in CI).
inline void checkMessage(const char* what) {
  static const bool skip = [] {
    const char* e = std::getenv("IACO3D_FUZZ_RAW_MESSAGES");
    return e && std::string(e) == "1";
  }();
  if (skip) return;
  for (const char* c = what; *c; ++c) {
    const auto u = static_cast<unsigned char>(*c);
    if ((u < 0x20 && u != '\n' && u != '\t') || u == 0x7f)
      violated(std::string("error message holds the control byte ") + std::to_string(u) + ": " +
               what);
  }
}

/// Runs f; returns true when it returned normally, false when it threw a tier-1 error (bad
/// input), and stops the fuzzer for anything else.
template <class F>
bool cleanly(F&& f) {
  try {
    f();
    return true;
  } catch (const InvalidInput& e) {
    checkMessage(e.what());
  } catch (const MapError& e) {
    checkMessage(e.what());
  } catch (const std::exception& e) {
    violated(std::string("unexpected exception (not InvalidInput/MapError): ") + e.what());
  } catch (...) {
    violated("unexpected non-std exception");
  }
  return false;
}

/// Writes the input to a file of this process with the given suffix and returns its path (the
/// readers under test take a path). The file is rewritten for every input.
inline std::string writeInput(const std::uint8_t* data, std::size_t size,
                              const std::string& suffix) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/iaco3d_fuzz_" +
                           std::to_string(::getpid()) + suffix;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  if (!out) violated("cannot write the fuzz input to " + path);
  return path;
}

}  // namespace iaco3d::fuzz
