#include "lib/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "lib/error.h"

namespace lyapkit {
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

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw Error(fmt::format("{}: cannot write {}: {}", what, path, std::strerror(err)));
}

// Writes `content` straight into an existing non-regular file (a device, a FIFO, stdout).
void write_directly(const std::string& path, const std::string& content, const std::string& what) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail(what, path, errno);
  const bool ok = write_all(fd, content);
  const int err = errno;
  ::close(fd);
  if (!ok) fail(what, path, err);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw Error(fmt::format("{}: the file name is empty", what));
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // of the final target of any link
  if (fs::is_directory(status)) throw Error(fmt::format("{}: {} is a folder", what, path));
  if (fs::exists(status) && !fs::is_regular_file(status))
    return write_directly(path, content, what);
  // The file to replace: the link's final target, so the link itself stays. A link into
  // /proc or /dev (/dev/stdout redirected to a file) is a stream, never replaced.
  fs::path target(path);
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target, ec)); ++hops) {
    if (hops == 40) fail(what, path, ELOOP);
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) fail(what, path, ec.value());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  const std::string resolved = fs::weakly_canonical(target, ec).string();
  if (resolved.rfind("/proc/", 0) == 0 || resolved.rfind("/dev/", 0) == 0 || names_stdout(path))
    return write_directly(path, content, what);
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
  if (!written || !closed || std::rename(temp.c_str(), target.c_str()) != 0) {
    if (written && closed) err = errno;
    ::unlink(temp.c_str());
    fail(what, path, err);
  }
}

bool names_stdout(const std::string& path) {
  struct stat file {};
  struct stat out {};
  return ::stat(path.c_str(), &file) == 0 && ::fstat(STDOUT_FILENO, &out) == 0 &&
         file.st_dev == out.st_dev && file.st_ino == out.st_ino;
}

}  // namespace lyapkit
