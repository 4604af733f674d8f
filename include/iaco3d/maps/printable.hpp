// iaco3d — file content quoted in a map error: printable, bounded, never raw bytes.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace iaco3d::detail {

/// `text` as it may appear in an error message: bytes outside printable ASCII become \xNN, and
/// text longer than `maxBytes` is cut, saying how long it was. Map files are untrusted: a binary
/// file read as text must not write control characters to a terminal or a log.
inline std::string printable(const std::string& text, std::size_t maxBytes = 40) {
  std::string out;
  const std::size_t n = text.size() < maxBytes ? text.size() : maxBytes;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += char(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", unsigned(c));
      out += buf;
    }
  }
  if (text.size() > maxBytes) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace iaco3d::detail
