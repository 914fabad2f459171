#include "csph/io/hdf5_file.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "csph/core/require.hpp"

namespace csph::h5 {

namespace fs = std::filesystem;

Id& Id::operator=(Id&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Id::reset() {
  if (id_ >= 0 && close_) close_(id_);  // errors on close are reported by File::close()
  id_ = H5I_INVALID_HID;
}

namespace {

void quiet_hdf5_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// Write files whose H5Fclose failed. HDF5 1.10 keeps such a file half closed: closing it again,
// or its exit handler H5F_term_package doing so, crashes (SIGSEGV in H5F__close_cb after a flush
// that hit ENOSPC). They are never closed again; library_close() then leaves the library alone.
std::atomic<int> g_unclosed{0};

herr_t close_file(hid_t id) {
  const herr_t r = H5Fclose(id);
  if (r < 0) g_unclosed.fetch_add(1);
  return r;
}

// The cause on the HDF5 error stack: the operating system's message where a driver call failed
// (the sec2 driver puts "errno = 28, error message = 'No space left on device'" in its text),
// else the innermost message, where the outer ones only say which API call failed.
std::string hdf5_error_text() {
  struct Found {
    std::string innermost, system;
  } found;
  auto cb = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    auto* f = static_cast<Found*>(out);
    if (!e || !e->desc) return 0;
    const std::string d = e->desc;
    if (f->innermost.empty()) f->innermost = d;
    const std::string key = "error message = '";
    if (const auto b = d.find(key); f->system.empty() && b != std::string::npos) {
      const auto st = b + key.size();
      f->system = d.substr(st, d.find('\'', st) - st);
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, cb, &found);
  H5Eclear2(H5E_DEFAULT);
  if (!found.system.empty()) return found.system;
  return found.innermost.empty() ? std::string() : "HDF5: " + found.innermost;
}

hid_t mem_type(Elem e) {
  switch (e) {
    case Elem::f64:
      return H5T_NATIVE_DOUBLE;
    case Elem::i64:
      return H5T_NATIVE_INT64;
    case Elem::i32:
      return H5T_NATIVE_INT32;
  }
  return H5T_NATIVE_DOUBLE;
}

// Selects the slab rows in `fspace` and returns the matching memory space (nothing selected
// when the slab is empty, so that an MPI rank without rows still joins a collective write).
Id select_slab(hid_t fspace, int cols, const RowSlab& s) {
  const hsize_t start[2] = {s.offset, 0};
  const hsize_t count[2] = {s.local, static_cast<hsize_t>(cols)};
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t mdims[2] = {s.local > 0 ? s.local : 1, static_cast<hsize_t>(cols)};
  Id mspace(H5Screate_simple(rank, mdims, nullptr), H5Sclose);
  if (s.local == 0) {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  } else {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  }
  return mspace;
}

}  // namespace

Id detail::string_type(bool variable, std::size_t size, H5T_cset_t cset) {
  Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, variable ? H5T_VARIABLE : size);
  H5Tset_cset(t, cset);
  return t;
}

namespace {
using detail::string_type;
Id vl_string_type() {
  return string_type(true, 0);
}
}  // namespace

hid_t File::check(hid_t id, const std::string& what) const {
  if (id < 0) fail(what);
  return id;
}

void File::check(herr_t status, const char* what, const std::string& name) const {
  if (status < 0) fail(std::string(what) + " '" + name + "'");
}

void File::fail(const std::string& what) const {
  fail(what, hdf5_error_text());
}

void File::fail(const std::string& what, const std::string& cause) const {
  std::string msg = path_ + ": " + what;
  if (!cause.empty()) msg += " (" + cause + ")";
  if (writing_) throw RuntimeFailure(msg);
  throw InputError(msg);
}

namespace {
// The access and transfer lists: MPI-IO and collective transfers with a group, else defaults.
Id access_list(const File& f) {
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (fapl.get() < 0) f.fail("cannot create a file access list");
  // Strong close: H5Fclose also closes anything still open, so the file is complete on return.
  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG);
  if (f.parallel() && H5Pset_fapl_mpio(fapl, f.comm().raw(), MPI_INFO_NULL) < 0)
    f.fail("cannot select MPI-IO");
  return fapl;
}
Id transfer_list(const File& f) {
  Id dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (dxpl.get() < 0) f.fail("cannot create a transfer list");
  if (f.parallel() && H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE) < 0)
    f.fail("cannot select collective transfers");
  return dxpl;
}
}  // namespace

File File::create(const std::string& path, const par::Comm& comm) {
  quiet_hdf5_errors();
  File f(path, true, comm);
  // Each rank's own property lists are agreed on before the collective create.
  const Id fapl = f.op([&] { return access_list(f); });
  f.op([&] {
    f.file_ = Id(f.check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl),
                         "cannot create HDF5 file"),
                 close_file);
  });
  f.dxpl_ = f.op([&] { return transfer_list(f); });
  return f;
}

File File::open_read(const std::string& path, const par::Comm& comm) {
  quiet_hdf5_errors();
  File f(path, false, comm);
  f.op([&] {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0) f.fail("not an HDF5 file");
  });
  // The checks above and the access list are agreed on first: H5Fopen is collective under MPI.
  const Id fapl = f.op([&] { return access_list(f); });
  f.op([&] {
    f.file_ = Id(f.check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), "cannot open HDF5 file"),
                 close_file);
  });
  f.dxpl_ = f.op([&] { return transfer_list(f); });
  return f;
}

File File::open_write(const std::string& path) {
  quiet_hdf5_errors();
  File f(path, true, par::Comm());
  const Id fapl = access_list(f);
  f.file_ =
      Id(f.check(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), "cannot open HDF5 file"), close_file);
  f.dxpl_ = transfer_list(f);
  return f;
}

void File::close() {
  op([&] {
    dxpl_.reset();
    if (file_.get() < 0) return;
    const hid_t id = file_.release();
    if (writing_ && H5Fflush(id, H5F_SCOPE_GLOBAL) < 0) {
      // The cause before the close's errors (which only say the cache is in a bad state).
      const std::string cause = hdf5_error_text();
      close_file(id);
      H5Eclear2(H5E_DEFAULT);
      fail("cannot write file", cause);
    }
    if (close_file(id) < 0) fail(writing_ ? "cannot write file" : "cannot close file");
  });
}

Id File::create_group(hid_t parent, const std::string& name) const {
  return op([&] {
    return Id(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    "cannot create group '" + name + "'"),
              H5Gclose);
  });
}

Id File::open_group(hid_t parent, const std::string& name) const {
  return op([&] {
    if (!has_link(parent, name)) fail("missing group '" + name + "'");
    return Id(
        check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open group '" + name + "'"),
        H5Gclose);
  });
}

bool File::has_link(hid_t parent, const std::string& name) const {
  return op([&] {
    const htri_t r = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
    if (r < 0) fail("cannot look up '" + name + "'");
    return r > 0;
  });
}

namespace {
template <class Fn>
void write_scalar_attr(const File& f, hid_t obj, const std::string& name, hid_t type, Fn write) {
  if (f.has_attr(obj, name) && H5Adelete(obj, name.c_str()) < 0)
    f.fail("cannot replace attribute '" + name + "'");
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.get() < 0 || write(a.get()) < 0) f.fail("cannot write attribute '" + name + "'");
}
}  // namespace

namespace {
template <class T>
std::string bytes_of(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T from_bytes(const std::string& b) {
  T v{};
  std::memcpy(&v, b.data(), std::min(b.size(), sizeof(T)));
  return v;
}
}  // namespace

std::string File::root_value(const std::string& mine, const std::string& name) const {
  if (!comm_.is_mpi()) return mine;
  std::string r = comm_.broadcast(mine, 0);
#ifdef NDEBUG
  (void)name;
#else
  // A value that differs between ranks is a caller's reduction missing (docs/parallel.md, I/O).
  if (r != mine) fail("'" + name + "' differs between ranks (the file takes rank 0's)");
#endif
  return r;
}

// The value is agreed on in a step of its own: a rank that fails its check must not leave the
// others creating the attribute (collective metadata) without it.
void File::write_attr(hid_t obj, const std::string& name, double v) const {
  const double w = op([&] { return from_bytes<double>(root_value(bytes_of(v), name)); });
  op([&] {
    write_scalar_attr(*this, obj, name, H5T_NATIVE_DOUBLE,
                      [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_DOUBLE, &w); });
  });
}

void File::write_attr(hid_t obj, const std::string& name, std::int64_t v) const {
  const auto w = op([&] { return from_bytes<std::int64_t>(root_value(bytes_of(v), name)); });
  op([&] {
    write_scalar_attr(*this, obj, name, H5T_NATIVE_INT64,
                      [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_INT64, &w); });
  });
}

void File::write_attr(hid_t obj, const std::string& name, const std::string& v) const {
  const std::string w = op([&] { return root_value(v, name); });
  op([&] {
    const Id t = vl_string_type();
    const char* p = w.c_str();
    write_scalar_attr(*this, obj, name, t, [&](hid_t a) { return H5Awrite(a, t, &p); });
  });
}

bool File::has_attr(hid_t obj, const std::string& name) const {
  return op([&] {
    const htri_t r = H5Aexists(obj, name.c_str());
    if (r < 0) fail("cannot look up attribute '" + name + "'");
    return r > 0;
  });
}

namespace {
// Opens attribute `name` and checks that its type is of class `cls`.
Id open_attr(const File& f, hid_t obj, const std::string& name, H5T_class_t cls, const char* kind) {
  if (!f.has_attr(obj, name)) f.fail("missing attribute '" + name + "'");
  Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.get() < 0) f.fail("cannot open attribute '" + name + "'");
  Id t(H5Aget_type(a), H5Tclose);
  Id s(H5Aget_space(a), H5Sclose);
  if (H5Tget_class(t) != cls || H5Sget_simple_extent_npoints(s) != 1)
    f.fail("attribute '" + name + "' is not a " + kind);
  return a;
}
}  // namespace

double File::read_attr_f64(hid_t obj, const std::string& name) const {
  return op([&] {
    const Id a = open_attr(*this, obj, name, H5T_FLOAT, "floating-point scalar");
    double v = 0;
    check(H5Aread(a, H5T_NATIVE_DOUBLE, &v), "cannot read attribute", name);
    return v;
  });
}

std::int64_t File::read_attr_i64(hid_t obj, const std::string& name) const {
  return op([&] {
    const Id a = open_attr(*this, obj, name, H5T_INTEGER, "integer scalar");
    std::int64_t v = 0;
    check(H5Aread(a, H5T_NATIVE_INT64, &v), "cannot read attribute", name);
    return v;
  });
}

std::string File::read_attr_string(hid_t obj, const std::string& name) const {
  return op([&] {
    const Id a = open_attr(*this, obj, name, H5T_STRING, "string");
    Id ftype(H5Aget_type(a), H5Tclose);
    const H5T_cset_t cset = H5Tget_cset(ftype);
    if (H5Tis_variable_str(ftype) > 0) {
      const Id t = string_type(true, 0, cset);
      char* p = nullptr;
      check(H5Aread(a, t, &p), "cannot read attribute", name);
      std::string s = p ? p : "";
      H5free_memory(p);
      return s;
    }
    const std::size_t n = H5Tget_size(ftype);
    const Id t = string_type(false, n, cset);
    std::string s(n, '\0');
    check(H5Aread(a, t, s.data()), "cannot read attribute", name);
    s.resize(s.find('\0') == std::string::npos ? n : s.find('\0'));
    return s;
  });
}

std::vector<std::string> File::attr_names(hid_t obj) const {
  return op([&] {
    std::vector<std::string> names;
    auto cb = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
      try {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
      } catch (...) {
        return -1;
      }
      return 0;
    };
    hsize_t idx = 0;
    if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, cb, &names) < 0)
      fail("cannot list attributes");
    return names;
  });
}

Id File::write_rows(hid_t parent, const std::string& name, Elem elem, int cols, const void* data,
                    RowSlab slab) const {
  // Checked in a step of its own: a rank with a bad slab must not leave the others in a collective.
  op([&] { CSPH_REQUIRE(cols >= 1 && slab.offset + slab.local <= slab.global, "bad row slab"); });
  return op([&] {
    const hsize_t dims[2] = {slab.global, static_cast<hsize_t>(cols)};
    Id fspace(check(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), "cannot create dataspace"),
              H5Sclose);
    // Parallel: no fill at allocation (every row is written), which would be a collective write.
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (parallel()) H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
    Id d(check(H5Dcreate2(parent, name.c_str(), mem_type(elem), fspace, H5P_DEFAULT,
                          parallel() ? dcpl.get() : H5P_DEFAULT, H5P_DEFAULT),
               "cannot create dataset '" + name + "'"),
         H5Dclose);
    const Id mspace = select_slab(fspace, cols, slab);
    const double dummy = 0;
    check(H5Dwrite(d, mem_type(elem), mspace, fspace, dxpl_, data ? data : &dummy),
          "cannot write dataset", name);
    return d;
  });
}

DatasetInfo File::dataset_info(hid_t parent, const std::string& name) const {
  return op([&] {
    DatasetInfo info;
    if (!has_link(parent, name)) return info;
    Id d(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset '" + name + "'"),
         H5Dclose);
    Id t(H5Dget_type(d), H5Tclose);
    Id s(H5Dget_space(d), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(s);
    if (rank < 0 || rank > 8) fail("dataset '" + name + "' has an unsupported shape");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    info.exists = true;
    info.is_float = H5Tget_class(t) == H5T_FLOAT;
    info.is_integer = H5Tget_class(t) == H5T_INTEGER;
    info.type_size = H5Tget_size(t);
    info.dims.assign(dims.begin(), dims.end());
    return info;
  });
}

void File::read_rows(hid_t parent, const std::string& name, Elem elem, int cols, void* data,
                     RowSlab slab) const {
  // Checked in a step of its own: a rank that fails here must not leave the others in H5Dread.
  op([&] {
    CSPH_REQUIRE(cols >= 1 && slab.offset + slab.local <= slab.global, "bad row slab");
    const DatasetInfo info = dataset_info(parent, name);
    if (!info.exists) fail("missing dataset '" + name + "'");
    const std::vector<std::uint64_t> want =
        cols == 1 ? std::vector<std::uint64_t>{slab.global}
                  : std::vector<std::uint64_t>{slab.global, static_cast<std::uint64_t>(cols)};
    if (info.dims != want) fail("dataset '" + name + "' has an unexpected shape");
  });
  op([&] {
    Id d(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset '" + name + "'"),
         H5Dclose);
    Id fspace(H5Dget_space(d), H5Sclose);
    const Id mspace = select_slab(fspace, cols, slab);
    double dummy = 0;
    check(H5Dread(d, mem_type(elem), mspace, fspace, dxpl_, data ? data : &dummy),
          "cannot read dataset", name);
  });
}

void library_init() {
  H5dont_atexit();
}

bool library_close() {
  if (g_unclosed.load() > 0) return false;
  return H5close() >= 0;
}

}  // namespace csph::h5
