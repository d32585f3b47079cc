// Durable publishing of a file: written under `<name>.partial`, fsynced, then renamed, so that a
// file under its final name is always complete. Internal to the library.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

namespace seep {

namespace fs = std::filesystem;

// Data must reach the disk before the rename that publishes it, or a power loss could leave a
// complete-looking name pointing at empty blocks.
inline void fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    throw std::system_error(errno, std::generic_category(), "open for fsync " + p.string());
  }
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  // Some file systems cannot fsync a directory (EINVAL); the file data are synced already.
  if (rc != 0 && !(directory && (saved == EINVAL || saved == EROFS))) {
    throw std::system_error(saved, std::generic_category(), "fsync " + p.string());
  }
}

inline fs::path with_suffix(const fs::path& p, std::string_view suffix) {
  fs::path out = p;
  out += std::string(suffix);
  return out;
}

} // namespace seep
