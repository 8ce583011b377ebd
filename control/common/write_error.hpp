// Writing output files at the edges (not real-time): a failed write or close is an error naming the file and the
// errno text, never a silent short file. WriteError is caught by the CLI (exit 1, "forcebot: failed: ...").
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <string>

namespace forcebot {

class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, int errno_value)
      : std::runtime_error(path + ": write failed: " + (errno_value ? std::strerror(errno_value) : "I/O error")),
        error(errno_value) {}
  int error;
};

// Flushes the stream and throws WriteError naming `path` if any write so far or the flush failed. (A stream that
// failed earlier keeps errno from its failed write(2): later operations on a failed stream make no system calls.)
inline void CheckWritten(std::ostream& out, const std::string& path) {
  if (out) {
    errno = 0;
    out.flush();
  }
  if (!out) throw WriteError(path, errno);
}

// Closes a file stream (an std::ofstream or std::fstream) and throws WriteError naming `path` if a write or the
// close failed.
template <class FileStream>
void CloseChecked(FileStream& out, const std::string& path) {
  CheckWritten(out, path);
  errno = 0;
  out.close();  // the data is flushed already: a failure here is the close(2) itself
  if (out.fail()) throw WriteError(path, errno);
}

// Writes `text` to `path` (created or truncated) with write(2) until done, optionally fsync(2), then close(2);
// throws WriteError naming `path` and the errno of the call that failed.
inline void WriteFileChecked(const std::string& path, const std::string& text, bool sync = false) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, errno);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      throw WriteError(path, e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync && ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw WriteError(path, e);
  }
  if (::close(fd) != 0) throw WriteError(path, errno);
}

}  // namespace forcebot
