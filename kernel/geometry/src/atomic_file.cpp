#include "dfsr/geometry/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "dfsr/geometry/types.hpp"

namespace dfsr {
namespace {

[[noreturn]] void Fail(const std::string& path, int error) {
  throw Error("cannot write " + path + ": " + std::strerror(error));
}

/// Writes all of `bytes` to `fd` (retrying short writes and EINTR); returns 0 or the errno.
int WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, errno);
  int error = WriteAll(fd, bytes);
  // close() reports what a delayed write could not store (NFS, quotas): checked like write.
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    Fail(path, error);
  }
}

void AppendToFile(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) Fail(path, errno);
  struct stat st {};
  const off_t before = ::fstat(fd, &st) == 0 ? st.st_size : -1;
  // On Linux a regular file takes the whole record in one write unless it fails (with
  // O_APPEND it then lands whole at the end even beside other appending processes).
  int error = WriteAll(fd, bytes);
  if (error != 0 && before >= 0 && ::ftruncate(fd, before) != 0) {
    // The cut failed too: say so, the file may now end in a partial record.
    const int cut = errno;
    ::close(fd);
    throw Error("cannot write " + path + ": " + std::strerror(error) +
                "; and cannot remove the partial record: " + std::strerror(cut));
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) Fail(path, error);
}

}  // namespace dfsr
