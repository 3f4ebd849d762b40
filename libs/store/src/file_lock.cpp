#include "canyon/store/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "store_index.hpp"

namespace canyon::store {
namespace {

std::string host_name() {
  char buf[256] = {0};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? buf : "?";
}

}  // namespace

FileLock::FileLock(const std::string& path, const std::string& what, Wait wait) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path + ": cannot open the writer lock: " + std::strerror(errno));
  int rc = 0;
  do {
    rc = ::flock(fd_, wait == Wait::Yes ? LOCK_EX : LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int e = errno;
    char holder[512] = {0};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    if (e == EWOULDBLOCK) {
      std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "";
      while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
      throw std::runtime_error(what + " is being written by another canyon" +
                               (who.empty() ? "" : " (" + who + ")") +
                               ": one writer at a time; wait for it to finish, or stop it");
    }
    throw std::runtime_error(path + ": cannot lock: " + std::strerror(e));
  }
  const std::string me = "pid " + std::to_string(::getpid()) + " on " + host_name() + " since " +
                         utc_now_iso8601() + "\n";
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // the holder's description is a courtesy: the lock itself is held
  }
}

FileLock::~FileLock() {
  ::close(fd_);
}

}  // namespace canyon::store
