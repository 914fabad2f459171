// An LD_PRELOAD shim for test_io_failure.py: write(), pwrite() and fsync() on a file whose path
// contains $CSPH_FAULT_PATH fail with errno $CSPH_FAULT_ERRNO (default EIO), as a failing disk
// would; with CSPH_FAULT_SYNC_ONLY=1 only fsync() fails (a write error the kernel reports late).
// Other files are untouched.
#include <dlfcn.h>
#include <sys/types.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

bool faulty(int fd, bool sync) {
  const char* want = std::getenv("CSPH_FAULT_PATH");
  if (!want || !*want) return false;
  const char* sync_only = std::getenv("CSPH_FAULT_SYNC_ONLY");
  if (!sync && sync_only && std::strcmp(sync_only, "1") == 0) return false;
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  if (!std::strstr(path, want)) return false;
  const char* e = std::getenv("CSPH_FAULT_ERRNO");
  errno = e ? std::atoi(e) : EIO;
  return true;
}

template <class Fn>
Fn real(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  static const auto f = real<ssize_t (*)(int, const void*, size_t)>("write");
  return faulty(fd, false) ? -1 : f(fd, buf, count);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t off) {
  static const auto f = real<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  return faulty(fd, false) ? -1 : f(fd, buf, count, off);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t off) {
  static const auto f = real<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite64");
  return faulty(fd, false) ? -1 : f(fd, buf, count, off);
}

int fsync(int fd) {
  static const auto f = real<int (*)(int)>("fsync");
  return faulty(fd, true) ? -1 : f(fd);
}

}  // extern "C"
