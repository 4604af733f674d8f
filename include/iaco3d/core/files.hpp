// iaco3d — opening a data file safely: only a regular file (symlinks resolved), its size known
// before a byte is read. A device (/dev/zero), a FIFO, a directory or a socket is refused at once
// with a MapError naming the path and what it is, so no reader blocks in open() or reads an
// endless stream. Core header: standard library only.
#pragma once

#include <cstdint>
#include <filesystem>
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
    throw MapError(std::string(what) + " '" + path + "' cannot be opened: " +
                   (ec ? ec.message() : std::string("no such file")));
  if (st.type() != fs::file_type::regular)
    throw MapError(std::string(what) + " '" + path + "' is " + describeFileType(st.type()) +
                   ": allowed a regular file (symbolic links to one are followed)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
    throw MapError(std::string(what) + " '" + path + "' cannot be sized: " + ec.message());
  if (size > max_bytes)
    throw MapError(std::string(what) + " '" + path + "' has " + detail::str(size) +
                   " bytes: allowed at most " + detail::str(max_bytes));
  return size;
}

}  // namespace iaco3d
