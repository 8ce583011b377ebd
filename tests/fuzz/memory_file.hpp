// For fuzz targets whose reader takes a path: the input bytes as an in-memory file (memfd), opened through
// /proc/self/fd/N. One file per process, rewritten for every input (no disk I/O, no temporary names).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace forcebot::fuzz {

// Writes data into the process's memory file and returns a path that opens it.
inline std::string AsMemoryFile(const uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("forcebot-fuzz-input", 0);
  if (fd < 0 || ftruncate(fd, 0) != 0) std::abort();
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, off_t(done));
    if (n <= 0) std::abort();
    done += std::size_t(n);
  }
  return "/proc/self/fd/" + std::to_string(fd);
}

}  // namespace forcebot::fuzz
