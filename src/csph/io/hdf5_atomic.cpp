// The collective side of h5::File (agreement on failure) and the atomic write of a file (temp
// name, then rename), serial or by a group of MPI ranks (docs/parallel.md, I/O).
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "csph/core/require.hpp"
#include "csph/io/hdf5_file.hpp"

namespace csph::h5 {

namespace fs = std::filesystem;

void File::sync(const std::string& mine) const {
  if (!comm_.is_mpi()) {
    if (!mine.empty()) throw RuntimeFailure(mine);  // not reached: serial calls never sync
    return;
  }
  const std::string first = comm_.agree_failure(
      mine.empty() || comm_.size() == 1 ? mine : fmt::format("rank {}: {}", comm_.rank(), mine));
  if (first.empty()) return;
  agreed_ = true;
  if (writing_) throw RuntimeFailure(first);
  throw InputError(first);
}

RowSlab File::rows_in_rank_order(std::uint64_t local) const {
  if (!comm_.is_mpi()) return RowSlab::serial(local);
  return op([&] {
    const auto n = static_cast<std::int64_t>(local);
    return RowSlab{std::uint64_t(comm_.exclusive_scan(n)), local, std::uint64_t(comm_.sum(n))};
  });
}

void File::guard(const std::function<void()>& body) const {
  if (!comm_.is_mpi()) {
    body();
    return;
  }
  // An exception from an agreed step was thrown on every rank at the same call; any other one is
  // this rank's alone and is agreed here, where the others wait at their next step (or below).
  try {
    body();
  } catch (const std::exception& e) {
    if (agreed_) throw;
    sync(e.what());
  } catch (...) {
    if (agreed_) throw;
    sync("unknown exception");
  }
  sync({});
}

void replace_file(const std::string& tmp_path, const std::string& final_path) {
  // fsync before rename: after a crash the final name holds either the old or the new complete
  // file, never a truncated one. A failed sync (EIO, a delayed ENOSPC) fails the write.
  if (const int fd = ::open(tmp_path.c_str(), O_RDONLY); fd >= 0) {
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0 && err != EINVAL)  // EINVAL: a file system without sync
      throw RuntimeFailure(tmp_path + ": cannot sync to disk (" + std::strerror(err) + ")");
  }
  std::error_code ec;
  fs::rename(tmp_path, final_path, ec);
  if (ec) throw RuntimeFailure(final_path + ": cannot rename temp file (" + ec.message() + ")");
  const fs::path dir = fs::path(final_path).parent_path();
  if (const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY); fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

namespace {

void create_parent(const std::string& path) {
  std::error_code ec;
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(path + ": cannot create directory (" + ec.message() + ")");
}

void write_serial(const std::string& path, const std::function<void(File&)>& body) {
  const std::string tmp = path + ".tmp";
  create_parent(path);
  std::error_code ec;
  try {
    File f = File::create(tmp);
    body(f);
    f.close();
    replace_file(tmp, path);
  } catch (...) {
    // Emptied first: a file HDF5 could not close stays open, and its unlinked blocks would stay
    // allocated on a full disk until the process ends (summary.json and log.txt need them).
    [[maybe_unused]] const int rc = ::truncate(tmp.c_str(), 0);  // fails if never created
    fs::remove(tmp, ec);
    throw;
  }
}

// Runs `fn` on the root alone and agrees on its failure: every rank returns or throws.
void on_root(const par::Comm& comm, const std::function<void()>& fn) {
  std::string err;
  if (comm.root()) {
    try {
      fn();
    } catch (const std::exception& e) {
      err = e.what();
    }
  }
  if (const std::string first = comm.agree_failure(err); !first.empty())
    throw RuntimeFailure(first);
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(File&)>& body,
                      const par::Comm& comm, const std::function<void(File&)>& root_body) {
  if (!comm.is_mpi()) {
    write_serial(path, body);  // `body` writes everything; root_body is for parallel files
    return;
  }
  const std::string tmp = path + ".tmp";
  on_root(comm, [&] { create_parent(path); });
  try {
    {
      File f = File::create(tmp, comm);
      f.guard([&] { body(f); });
      f.close();  // collective; every rank's rows are in the file after it
    }
    on_root(comm, [&] {
      if (root_body) {
        File f = File::open_write(tmp);
        root_body(f);
        f.close();
      }
      replace_file(tmp, path);
    });
  } catch (...) {
    // Every rank is here (each step above agrees); the root removes what it created.
    std::error_code ec;
    if (comm.root()) {
      [[maybe_unused]] const int rc = ::truncate(tmp.c_str(), 0);
      fs::remove(tmp, ec);
    }
    throw;
  }
}

}  // namespace csph::h5
