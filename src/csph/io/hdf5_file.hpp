#pragma once
// A small RAII layer over the HDF5 C API, just what snapshots and checkpoints need (design.md
// section 6). HDF5's automatic error printing is switched off; every failure becomes an exception
// naming the file: RuntimeFailure for a file opened to write, InputError for one opened to read.
//
// Datasets are written and read as row slabs (RowSlab: local rows at a global offset) from one
// contiguous buffer, through one transfer property list, so that an MPI build can switch the file
// access list to MPI-IO and the transfer list to collective without touching the callers.
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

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
  static File create(const std::string& path);
  // Opens an existing file read-only. Missing, unreadable or non-HDF5 files throw InputError.
  static File open_read(const std::string& path);

  File(File&&) = default;
  File& operator=(File&&) = default;
  ~File() = default;  // closes quietly; call close() to see write failures

  const std::string& path() const { return path_; }
  hid_t root() const { return file_.get(); }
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

 private:
  [[noreturn]] void fail(const std::string& what, const std::string& cause) const;
  File(std::string path, bool writing) : path_(std::move(path)), writing_(writing) {}
  hid_t check(hid_t id, const std::string& what) const;
  void check(herr_t status, const char* what, const std::string& name) const;

  std::string path_;
  bool writing_ = false;
  Id file_;
  Id dxpl_;  // dataset transfer list (default now; collective under MPI)
};

// Writes `path` atomically: `body` fills a fresh file at path + ".tmp", which is closed, synced and
// renamed over `path`. Parent directories are created. On any failure the temp file is removed and
// RuntimeFailure (or the body's exception) propagates; an existing `path` is left untouched.
void write_atomically(const std::string& path, const std::function<void(File&)>& body);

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
