// Paths that are not regular files (issue 25): what every reader must refuse by name, at once,
// before it opens them (a FIFO blocks open(), a device is an endless stream).
#pragma once

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace iaco3d::test {

/// One special path and the words its refusal must contain.
struct SpecialFile {
  std::string path;
  std::string kind;  ///< "is a character device", "is a FIFO", ...
};

/// Creates, in `dir`, files named `stem` + `ext` that are not regular files: /dev/zero and
/// /dev/urandom behind symbolic links, a FIFO, a directory and a Unix socket; returns them with
/// the kind each is refused as. The socket stays bound until the directory is removed.
inline std::vector<SpecialFile> makeSpecialFiles(const std::string& dir, const std::string& ext) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  std::vector<SpecialFile> out;
  const auto at = [&](const char* stem) { return (fs::path(dir) / (stem + ext)).string(); };
  fs::create_symlink("/dev/zero", at("zero"));
  out.push_back({at("zero"), "is a character device"});
  fs::create_symlink("/dev/urandom", at("urandom"));
  out.push_back({at("urandom"), "is a character device"});
  if (::mkfifo(at("fifo").c_str(), 0600) == 0) out.push_back({at("fifo"), "is a FIFO"});
  fs::create_directories(at("directory"));
  out.push_back({at("directory"), "is a directory"});
  const std::string sock = at("socket");
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (sock.size() < sizeof addr.sun_path) {
    std::memcpy(addr.sun_path, sock.c_str(), sock.size() + 1);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0)
      out.push_back({sock, "is a socket"});
    if (fd >= 0) ::close(fd);  // the socket file stays, which is all the readers see
  }
  return out;
}

}  // namespace iaco3d::test
