#include "lib/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "lib/error.h"

namespace lyapkit {
namespace {

// Writes all of `content` to `fd`; false (errno set) on a short or failed write.
bool write_all(int fd, const std::string& content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw Error(fmt::format("{}: cannot write {}: {}", what, path, std::strerror(err)));
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw Error(fmt::format("{}: the file name is empty", what));
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_directory(status)) throw Error(fmt::format("{}: {} is a folder", what, path));
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) fail(what, path, errno);
    const bool ok = write_all(fd, content);
    const int err = errno;
    ::close(fd);
    if (!ok) fail(what, path, err);
    return;
  }
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string temp = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail(what, path, errno);
  temp = name.data();
  // mkstemp makes the file 0600: keep the mode of the file replaced, else rw-r--r--.
  const mode_t mode = fs::exists(status) ? static_cast<mode_t>(status.permissions()) : 0644;
  const bool written =
      write_all(fd, content) && ::fsync(fd) == 0 && ::fchmod(fd, mode & 07777) == 0;
  int err = errno;
  const bool closed = ::close(fd) == 0;
  if (written && !closed) err = errno;
  if (!written || !closed || std::rename(temp.c_str(), path.c_str()) != 0) {
    if (written && closed) err = errno;
    ::unlink(temp.c_str());
    fail(what, path, err);
  }
}

}  // namespace lyapkit
