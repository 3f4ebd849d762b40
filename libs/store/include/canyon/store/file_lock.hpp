#pragma once
// An exclusive advisory lock (flock) on a file, held while the object lives; the kernel
// releases it when the process ends, however it ends. The file says who holds it ("pid N on
// HOST since T"). The store's writers take it without waiting (one writer at a time, the
// second refused naming the first); `canyon store export` waits for it (one export per folder).

#include <string>

namespace canyon::store {

class FileLock {
 public:
  enum class Wait { No, Yes };
  // Wait::No: throws std::runtime_error saying that `what` is being written by the holder when
  // another process holds the lock. Throws std::runtime_error naming `path` when the file cannot
  // be opened or locked.
  FileLock(const std::string& path, const std::string& what, Wait wait = Wait::No);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace canyon::store
