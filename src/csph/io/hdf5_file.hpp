#pragma once
// A small RAII layer over the HDF5 C API, just what snapshots and checkpoints need (design.md
// section 6). HDF5's automatic error printing is switched off; every failure becomes an exception
// naming the file: RuntimeFailure for a file opened to write, InputError for one opened to read.
//
// Datasets are written and read as row slabs (RowSlab: local rows at a global offset) from one
// contiguous buffer, through one transfer property list.
//
// A File opened with an MPI group (par::Comm::is_mpi()) is parallel HDF5 (docs/parallel.md, I/O):
// the file access list is MPI-IO and the transfer list collective, so every rank of the group makes
// every call of this class, in the same order, each with its own slab. Attributes are metadata:
// every rank writes rank 0's value (a debug build checks that they agree); string-list datasets
// are written by the root alone (write_atomically's root_body). Each
// call is a step of the file's collective sequence: the ranks agree on failure before it (a rank
// that failed in the caller's code between two calls stops the others there) and after it (a rank
// on which HDF5 failed), so that a failure on one rank is an exception on every rank, never a hang.
// A File opened without a group (the default) is serial and makes no MPI call.
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "csph/parallel/comm.hpp"

namespace csph::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer close) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }

  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: lets an Id go straight into H5 calls
  void reset();
  hid_t release() {  // gives up ownership without closing
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

// Element types of row datasets, stored as the native (little-endian IEEE / two's complement) type
// so that doubles read back bit for bit.
enum class Elem { f64, i64, i32 };

// Rows [offset, offset + local) of a dataset with `global` rows. Serial: {0, n, n}.
struct RowSlab {
  std::uint64_t offset = 0;
  std::uint64_t local = 0;
  std::uint64_t global = 0;
  static RowSlab serial(std::uint64_t n) { return {0, n, n}; }
};

struct DatasetInfo {
  bool exists = false;
  bool is_float = false;    // H5T_FLOAT
  bool is_integer = false;  // H5T_INTEGER
  std::size_t type_size = 0;
  std::vector<std::uint64_t> dims;
};

class File {
 public:
  // Creates (truncates) `path` for writing. Failures throw RuntimeFailure.
  static File create(const std::string& path, const par::Comm& comm = par::Comm());
  // Opens an existing file read-only. Missing, unreadable or non-HDF5 files throw InputError.
  static File open_read(const std::string& path, const par::Comm& comm = par::Comm());
  // Opens an existing file for writing, serially (the root's additions after a parallel write).
  static File open_write(const std::string& path);

  File(File&&) = default;
  File& operator=(File&&) = default;
  ~File() = default;  // closes quietly; call close() to see write failures

  const std::string& path() const { return path_; }
  hid_t root() const { return file_.get(); }
  const par::Comm& comm() const { return comm_; }
  bool parallel() const { return comm_.is_mpi(); }
  // This rank's `local` rows in rank order: offset = their sum over the ranks below, global = the
  // sum over all (a step of the collective sequence). Serial: RowSlab::serial(local).
  RowSlab rows_in_rank_order(std::uint64_t local) const;
  // Runs `body` (the caller's sequence of calls on this file) so that an exception on any rank
  // becomes one on every rank, at the latest when `body` returns: RuntimeFailure for a file
  // opened to write, InputError for one opened to read, with the lowest failing rank's message.
  // Serial: body().
  void guard(const std::function<void()>& body) const;
  // Flushes and closes; throws if HDF5 reports a failure.
  void close();

  Id create_group(hid_t parent, const std::string& name) const;
  Id open_group(hid_t parent, const std::string& name) const;
  bool has_link(hid_t parent, const std::string& name) const;

  void write_attr(hid_t obj, const std::string& name, double v) const;
  void write_attr(hid_t obj, const std::string& name, std::int64_t v) const;
  void write_attr(hid_t obj, const std::string& name, const std::string& v) const;
  bool has_attr(hid_t obj, const std::string& name) const;
  double read_attr_f64(hid_t obj, const std::string& name) const;
  std::int64_t read_attr_i64(hid_t obj, const std::string& name) const;
  std::string read_attr_string(hid_t obj, const std::string& name) const;
  std::vector<std::string> attr_names(hid_t obj) const;  // in name order

  // Creates dataset `name` with shape {global} (cols == 1) or {global, cols} and writes the slab
  // from `data` (slab.local rows of cols elements each, contiguous). Returns the open dataset so
  // that the caller can attach attributes.
  Id write_rows(hid_t parent, const std::string& name, Elem elem, int cols, const void* data,
                RowSlab slab) const;
  DatasetInfo dataset_info(hid_t parent, const std::string& name) const;
  // Reads the slab into `data`; the dataset's shape must be {global} / {global, cols}.
  void read_rows(hid_t parent, const std::string& name, Elem elem, int cols, void* data,
                 RowSlab slab) const;

  // One-dimensional dataset of variable-length UTF-8 strings.
  void write_strings(hid_t parent, const std::string& name,
                     const std::vector<std::string>& v) const;
  std::vector<std::string> read_strings(hid_t parent, const std::string& name) const;

  // Throws RuntimeFailure (writing) or InputError (reading) with the file name, `what` and the
  // innermost HDF5 error message, then clears the HDF5 error stack.
  [[noreturn]] void fail(const std::string& what) const;
  [[noreturn]] void fail(const std::string& what, const std::string& cause) const;

 private:
  File(std::string path, bool writing, const par::Comm& comm)
      : path_(std::move(path)), writing_(writing), comm_(comm) {}
  hid_t check(hid_t id, const std::string& what) const;
  void check(herr_t status, const char* what, const std::string& name) const;
  // Under MPI: agree on `mine` ("" = no failure on this rank); throws the agreed failure.
  void sync(const std::string& mine) const;
  // One step of the collective sequence (see the top of this file); serial: fn().
  template <class Fn>
  auto op(Fn&& fn) const -> decltype(fn());
  // The value of rank 0 on every rank (debug builds: fails where this rank's differs).
  std::string root_value(const std::string& mine, const std::string& name) const;

  std::string path_;
  bool writing_ = false;
  par::Comm comm_;
  Id file_;
  Id dxpl_;                      // dataset transfer list (collective under MPI)
  mutable int depth_ = 0;        // nesting of op(): only the outermost call agrees
  mutable bool agreed_ = false;  // an agreed failure was thrown (guard() does not agree again)
};

template <class Fn>
auto File::op(Fn&& fn) const -> decltype(fn()) {
  if (!comm_.is_mpi() || depth_ > 0) return fn();
  sync({});
  struct Depth {
    int& d;
    explicit Depth(int& x) : d(x) { ++d; }
    ~Depth() { --d; }
  };
  std::string err;
  if constexpr (std::is_void_v<decltype(fn())>) {
    try {
      const Depth in(depth_);
      fn();
    } catch (const std::exception& e) {
      err = e.what();
    }
    sync(err);
  } else {
    decltype(fn()) out{};
    try {
      const Depth in(depth_);
      out = fn();
    } catch (const std::exception& e) {
      err = e.what();
    }
    sync(err);
    return out;
  }
}

namespace detail {
// Strings are written as UTF-8; read with the file's character set, since HDF5 converts
// between none (reading an ASCII string through a UTF-8 memory type fails).
Id string_type(bool variable, std::size_t size, H5T_cset_t cset = H5T_CSET_UTF8);
}  // namespace detail

// Writes `path` atomically: `body` fills a fresh file at path + ".tmp", which is closed, synced and
// renamed over `path`. Parent directories are created. On any failure the temp file is removed and
// RuntimeFailure (or the body's exception) propagates; an existing `path` is left untouched.
// With an MPI group every rank calls it: `body` runs on every rank against the parallel file,
// then the root alone runs `root_body` on the closed file reopened serially (for what parallel
// HDF5 cannot write, such as variable-length string datasets), syncs and renames it; every rank
// returns or throws the same failure. Serially `body` writes everything and root_body is unused.
void write_atomically(const std::string& path, const std::function<void(File&)>& body,
                      const par::Comm& comm = par::Comm(),
                      const std::function<void(File&)>& root_body = nullptr);

// Renames a fully written temp file over `final_path` after syncing it to disk; throws
// RuntimeFailure. Shared with the text outputs (XDMF) that need the same guarantee.
void replace_file(const std::string& tmp_path, const std::string& final_path);

// The library's life in a process (apps/main.cpp). library_init() comes before any other HDF5
// call and removes HDF5's exit handler; library_close() closes the library at a controlled point
// instead (H5close: every identifier still open, then the library). A write file whose close
// failed (a full disk, a file-size limit, an I/O error) is left half closed by HDF5 1.10, and
// closing it again crashes: library_close() then returns false without touching the library,
// and the process exits with it open (its temp file is already emptied and removed).
void library_init();
bool library_close();

}  // namespace csph::h5
