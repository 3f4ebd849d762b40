#include "canyon/store/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace canyon::store {
namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& path) {
  // Built by append: GCC 12 warns falsely (-Wrestrict) on a chain of operator+ here.
  std::string msg = path;
  msg.append(": ").append(what).append(": ").append(std::strerror(errno));
  throw std::runtime_error(msg);
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail("cannot open for fsync", path);
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync failed", path);
  }
  ::close(fd);
}
}  // namespace

std::string part_path(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / (".canyon-part." + p.filename().string())).string();
}

void commit_part(const std::string& path) {
  const std::string part = part_path(path);
  fsync_path(part, O_RDONLY);
  if (::rename(part.c_str(), path.c_str()) != 0) fail("cannot rename the .part file into", path);
  fs::path dir = fs::path(path).parent_path();
  fsync_path(dir.empty() ? std::string(".") : dir.string(), O_RDONLY | O_DIRECTORY);
}

void write_file_durably(const std::string& path, const std::string& content) {
  const std::string part = part_path(path);
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail("cannot create", part);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(part.c_str());
      errno = e;
      fail("write failed", part);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    ::unlink(part.c_str());
    fail("close failed", part);
  }
  commit_part(path);
}

bool remove_part_of(const std::string& path) {
  std::error_code ec;
  return fs::remove(part_path(path), ec);
}

DurableStream::DurableStream(std::string path)
    : path_(std::move(path)), out_(part_path(path_), std::ios::binary) {
  if (!out_) throw std::runtime_error(part_path(path_) + ": cannot create");
}

DurableStream::~DurableStream() {
  if (committed_) return;
  out_.close();
  remove_part_of(path_);
}

void DurableStream::commit() {
  out_.close();
  if (!out_) throw std::runtime_error(part_path(path_) + ": write failed");
  commit_part(path_);
  committed_ = true;
}

}  // namespace canyon::store
