// iaco3d — opening a data file safely: only a regular file (symlinks resolved), its size known
// before a byte is read. A device (/dev/zero), a FIFO, a directory or a socket is refused at once
// with a MapError naming the path and what it is, so no reader blocks in open() or reads an
// endless stream. Core header: standard library only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <streambuf>
#include <string>
#include <system_error>

#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// What kind of file `path` names (after following symlinks), for error messages.
inline const char* describeFileType(std::filesystem::file_type t) {
  using std::filesystem::file_type;
  switch (t) {
    case file_type::regular: return "a regular file";
    case file_type::directory: return "a directory";
    case file_type::symlink: return "a dangling symbolic link";
    case file_type::block: return "a block device";
    case file_type::character: return "a character device";
    case file_type::fifo: return "a FIFO (named pipe)";
    case file_type::socket: return "a socket";
    case file_type::not_found: return "missing";
    default: return "not a regular file";
  }
}

/// Checks that `path` is a regular file of at most `max_bytes` bytes and returns its size;
/// throws MapError naming `what`, the path and what it is otherwise. Never opens the file.
inline std::uintmax_t requireRegularFile(const std::string& path, const char* what,
                                         std::uintmax_t max_bytes = UINTMAX_MAX) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symlinks
  if (st.type() == fs::file_type::not_found || (ec && st.type() == fs::file_type::none))
    throw MapError("cannot open " + std::string(what) + " '" + path +
                   "': " + (ec ? ec.message() : std::string("no such file")));
  if (st.type() != fs::file_type::regular)
    throw MapError(std::string(what) + " '" + path + "' is " + describeFileType(st.type()) +
                   ": allowed a regular file (symbolic links to one are followed)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw MapError(std::string(what) + " '" + path + "' cannot be sized: " + ec.message());
  if (size > max_bytes)
    throw MapError(std::string(what) + " '" + path + "' has " + detail::str(size) +
                   " bytes: allowed at most " + detail::str(max_bytes));
  return size;
}

/// How a bounded read ended.
enum class BoundedRead {
  kOk,       ///< a token (or line) of at most the bound was read
  kEnd,      ///< nothing left (the stream is at its end; its failbit is set, as `>>` would)
  kTooLong,  ///< the token (or line) runs past the bound: `out` holds its first max_chars
};

/// Reads the next whitespace-separated token into `out`, at most `max_chars` characters: the
/// bounded `in >> out` of every header reader, so no damaged file (or a stream with no
/// whitespace at all) can grow a string without bound. Reads the stream buffer directly.
inline BoundedRead readToken(std::istream& in, std::string& out, std::size_t max_chars) {
  out.clear();
  std::streambuf* sb = in.rdbuf();
  using Tr = std::char_traits<char>;
  const auto space = [](int c) {
    return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  };
  int c = sb ? sb->sgetc() : Tr::eof();
  while (c != Tr::eof() && space(c)) c = sb->snextc();
  if (c == Tr::eof()) {
    in.setstate(std::ios::eofbit | std::ios::failbit);
    return BoundedRead::kEnd;
  }
  while (c != Tr::eof() && !space(c)) {
    if (out.size() == max_chars) return BoundedRead::kTooLong;
    out.push_back(Tr::to_char_type(c));
    c = sb->snextc();
  }
  if (c == Tr::eof()) in.setstate(std::ios::eofbit);
  return BoundedRead::kOk;
}

/// Reads the rest of the line (without its '\n') into `out`, at most `max_chars` characters:
/// the bounded std::getline.
inline BoundedRead readLine(std::istream& in, std::string& out, std::size_t max_chars) {
  out.clear();
  std::streambuf* sb = in.rdbuf();
  using Tr = std::char_traits<char>;
  int c = sb ? sb->sgetc() : Tr::eof();
  if (c == Tr::eof()) {
    in.setstate(std::ios::eofbit | std::ios::failbit);
    return BoundedRead::kEnd;
  }
  while (c != Tr::eof() && c != '\n') {
    if (out.size() == max_chars) return BoundedRead::kTooLong;
    out.push_back(Tr::to_char_type(c));
    c = sb->snextc();
  }
  if (c == Tr::eof())
    in.setstate(std::ios::eofbit);
  else
    sb->sbumpc();  // the '\n'
  return BoundedRead::kOk;
}

}  // namespace iaco3d
