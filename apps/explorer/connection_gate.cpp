#include "apps/explorer/connection_gate.h"

#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace lyapkit::explorer {

namespace {

// The local TCP port of socket `fd`, or -1 for another kind of socket or file.
int local_port(int fd) {
  sockaddr_storage address{};
  socklen_t length = sizeof address;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return -1;
  if (address.ss_family == AF_INET)
    return ntohs(reinterpret_cast<const sockaddr_in&>(address).sin_port);
  if (address.ss_family == AF_INET6)
    return ntohs(reinterpret_cast<const sockaddr_in6&>(address).sin6_port);
  return -1;
}

bool connected(int fd) {
  sockaddr_storage peer{};
  socklen_t length = sizeof peer;
  return ::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &length) == 0;
}

// Ends the connection on `fd` unread: shut down and reset (SO_LINGER 0), and the descriptor
// itself replaced by /dev/null, on which cpp-httplib's first read fails (it then closes that).
void reset_unread(int fd) {
  const linger reset{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
  ::shutdown(fd, SHUT_RDWR);
  const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null < 0) return;  // shut down all the same: cpp-httplib reads at most what came before
  ::dup2(null, fd);
  ::close(null);
}

// Sets the bytes queued on `fd` before poll() calls it readable.
void set_low_water(int fd, int bytes) {
  ::setsockopt(fd, SOL_SOCKET, SO_RCVLOWAT, &bytes, sizeof bytes);
}

// Waits until the request head on `fd` has arrived whole (peeked, not read: cpp-httplib reads
// it), or the peer stopped sending, or the gate refuses it: over kHeadSeconds, or kMaxHeadBytes
// without the blank line. A refused connection is reset unread. Between two looks it sleeps
// until more bytes than it saw are queued (SO_RCVLOWAT, put back to 1 before it returns).
void gate(int fd) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(kHeadSeconds));
  std::vector<char> head(kMaxHeadBytes);
  bool refused = true;
  for (auto now = Clock::now(); now < deadline; now = Clock::now()) {
    const ssize_t n = ::recv(fd, head.data(), head.size(), MSG_PEEK | MSG_DONTWAIT);
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      refused = false;  // a failed connection: cpp-httplib's read fails too
      break;
    }
    const std::size_t seen = n > 0 ? static_cast<std::size_t>(n) : 0;
    if (n == 0 || std::string_view(head.data(), seen).find("\r\n\r\n") != std::string_view::npos) {
      refused = false;  // closed by the peer (nothing to serve), or the whole head
      break;
    }
    if (seen == head.size()) break;  // too long
    set_low_water(fd, static_cast<int>(seen) + 1);
    pollfd p{fd, POLLIN | POLLRDHUP, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    if (::poll(&p, 1, static_cast<int>(left.count()) + 1) > 0 &&
        (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0) {
      refused = false;  // the peer stopped sending: its head is what cpp-httplib gets
      break;
    }
  }
  set_low_water(fd, 1);
  if (refused) reset_unread(fd);
}

}  // namespace

GatedThreadPool::GatedThreadPool(std::size_t threads, const int& port)
    : pool_(threads), port_(port) {}

int GatedThreadPool::claim_accepted(ino_t& inode) {
  DIR* dir = ::opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  int found = -1;
  std::lock_guard<std::mutex> lock(mutex_);
  while (const dirent* entry = ::readdir(dir)) {
    const int fd = std::atoi(entry->d_name);
    struct stat st {};
    if (entry->d_name[0] == '.' || fd == ::dirfd(dir) || ::fstat(fd, &st) != 0 ||
        !S_ISSOCK(st.st_mode) || claimed_.count(st.st_ino) > 0 || local_port(fd) != port_ ||
        !connected(fd))
      continue;
    found = fd;
    inode = st.st_ino;
    break;
  }
  ::closedir(dir);
  if (found >= 0) claimed_.insert(inode);
  return found;
}

void GatedThreadPool::enqueue(std::function<void()> fn) {
  ino_t inode = 0;
  const int fd = claim_accepted(inode);
  pool_.enqueue([this, fn = std::move(fn), fd, inode] {
    if (fd >= 0) gate(fd);
    fn();  // serves and closes the connection
    if (fd >= 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      claimed_.erase(inode);
    }
  });
}

void GatedThreadPool::shutdown() { pool_.shutdown(); }

}  // namespace lyapkit::explorer
