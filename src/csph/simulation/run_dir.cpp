// REFERENCES: docs/equations.md E141 (output size estimate).
#include "csph/simulation/run_dir.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "csph/core/require.hpp"
#include "csph/parallel/comm.hpp"

namespace fs = std::filesystem;

namespace csph {

namespace {
// The lock on the calling rank; "" when taken, else why not.
std::string try_lock(const std::string& dir, int& fd) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fmt::format("output directory '{}' cannot be created ({})", dir, ec.message());
  const std::string path = (fs::path(dir) / ".csph.lock").string();
  fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return fmt::format("cannot open the lock file {}: {}", path, std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string pid;
    // The holder writes its PID just after taking the lock: give it a moment.
    for (int k = 0; k < 20 && pid.empty(); ++k) {
      char buf[32] = {};
      const ssize_t r = ::pread(fd, buf, sizeof buf - 1, 0);
      if (r > 0) pid.assign(buf, static_cast<std::size_t>(r));
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      if (pid.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::close(fd);
    fd = -1;
    if (err != EWOULDBLOCK) return fmt::format("cannot lock {}: {}", path, std::strerror(err));
    return fmt::format(
        "run directory '{}' is in use by another csph process (PID {}, lock {}): one run per "
        "directory",
        dir, pid.empty() ? std::string("unknown") : pid, path);
  }
  const std::string me = fmt::format("{}\n", ::getpid());
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    return fmt::format("cannot write the lock file {}: {}", path, std::strerror(errno));
  return {};
}
}  // namespace

RunDirLock RunDirLock::acquire(const std::string& dir) {
  const par::Comm& world = par::Comm::world();
  RunDirLock lock;
  std::string err;
  if (world.root()) err = try_lock(dir, lock.fd_);
  err = world.broadcast(err, 0);
  if (!err.empty()) throw InputError(err);
  return lock;
}

RunDirLock& RunDirLock::operator=(RunDirLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

RunDirLock::~RunDirLock() {
  // The file stays: unlinking it would let a process that opened it meanwhile lock a dead inode.
  if (fd_ >= 0) ::close(fd_);
}

int clear_run_outputs(const std::string& dir) {
  const par::Comm& world = par::Comm::world();
  std::string err;
  int removed = 0;
  if (world.root()) {
    for (const char* name :
         {"snapshots", "checkpoints", "snapshots.xdmf", "snapshots.xdmf.tmp", "probes.csv",
          "summary.json", "summary.json.tmp", "log.txt", "used_deck.toml", "analysis", "figures"}) {
      std::error_code ec;
      const fs::path p = fs::path(dir) / name;
      if (!fs::exists(fs::symlink_status(p, ec))) continue;
      fs::remove_all(p, ec);
      if (ec) {
        err =
            fmt::format("cannot clear the earlier run's {} from '{}': {}", name, dir, ec.message());
        break;
      }
      ++removed;
    }
  }
  err = world.broadcast(err, 0);
  if (!err.empty()) throw InputError(err);
  return removed;
}

double estimate_output_bytes(const SimulationConfig& cfg, double n, double bytes_per_particle) {
  const OutputSpec& o = cfg.output;
  const double t_end = cfg.run.t_end;
  // E141: snapshots at t = 0, at the listed times, every snapshot_every and at t_end; a
  // checkpoint every checkpoint_every (each file all fields of every particle).
  double files = 2.0 + static_cast<double>(o.snapshot_times.size());
  if (o.snapshot_every > 0) files += std::floor(t_end / o.snapshot_every);
  if (o.checkpoint_every > 0) files += std::floor(t_end / o.checkpoint_every);
  return files * n * bytes_per_particle;
}

double free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return -1;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out)
    throw RuntimeFailure(fmt::format("cannot write {} ({})", path.string(), std::strerror(errno)));
}

bool fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a file that cannot sync
  ::close(fd);
  return ok;
}

bool cut_probes_csv(const std::string& path, std::int64_t bytes, const std::string& header) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || bytes <= 0 || size < static_cast<std::uintmax_t>(bytes)) return false;
  std::string first;
  {
    std::ifstream in(path);
    std::getline(in, first);
  }
  if (first != header) return false;
  fs::resize_file(path, static_cast<std::uintmax_t>(bytes), ec);
  return !ec;
}

}  // namespace csph
