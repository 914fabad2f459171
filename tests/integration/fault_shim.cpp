// An LD_PRELOAD shim for test_io_failure.py: write(), pwrite() and fsync() on a file whose path
// contains $CSPH_FAULT_PATH fail with errno $CSPH_FAULT_ERRNO (default EIO), as a failing disk
// would; with CSPH_FAULT_SYNC_ONLY=1 only fsync() fails (a write error the kernel reports late).
// Other files are untouched. With CSPH_SIGNAL_READ_PATH set, the process raises SIGTERM once,
// in the read of such a file after CSPH_SIGNAL_READ_SKIP (default 0) earlier ones: a signal that
// arrives at a known point of a restart's setup (test_reliability.py).
#include <dlfcn.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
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

bool fd_matches(int fd, const char* want) {
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return std::strstr(path, want) != nullptr;
}

void maybe_signal(int fd) {
  static std::atomic<long> seen{0};
  const char* want = std::getenv("CSPH_SIGNAL_READ_PATH");
  if (!want || !*want || !fd_matches(fd, want)) return;
  const char* s = std::getenv("CSPH_SIGNAL_READ_SKIP");
  if (seen++ == (s ? std::atol(s) : 0)) raise(SIGTERM);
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

ssize_t read(int fd, void* buf, size_t count) {
  static const auto f = real<ssize_t (*)(int, void*, size_t)>("read");
  maybe_signal(fd);
  return f(fd, buf, count);
}

ssize_t pread(int fd, void* buf, size_t count, off_t off) {
  static const auto f = real<ssize_t (*)(int, void*, size_t, off_t)>("pread");
  maybe_signal(fd);
  return f(fd, buf, count, off);
}

ssize_t pread64(int fd, void* buf, size_t count, off_t off) {
  static const auto f = real<ssize_t (*)(int, void*, size_t, off_t)>("pread64");
  maybe_signal(fd);
  return f(fd, buf, count, off);
}

int fsync(int fd) {
  static const auto f = real<int (*)(int)>("fsync");
  return faulty(fd, true) ? -1 : f(fd);
}

}  // extern "C"
