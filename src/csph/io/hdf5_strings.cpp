// The string-list datasets of h5::File (the material names of a snapshot).
#include "csph/io/hdf5_file.hpp"

namespace csph::h5 {

using detail::string_type;

void File::write_strings(hid_t parent, const std::string& name,
                         const std::vector<std::string>& v) const {
  op([&] {
    // Parallel HDF5 1.10 cannot write variable-length data: the root writes such datasets into the
    // closed file (write_atomically's root_body).
    if (parallel()) fail("cannot write the string list '" + name + "' in parallel");
    const Id t = string_type(true, 0);
    const hsize_t n = v.size();
    Id space(check(H5Screate_simple(1, &n, nullptr), "cannot create dataspace"), H5Sclose);
    Id d(check(H5Dcreate2(parent, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               "cannot create dataset '" + name + "'"),
         H5Dclose);
    if (v.empty()) return;
    std::vector<const char*> p;
    for (const auto& s : v) p.push_back(s.c_str());
    check(H5Dwrite(d, t, H5S_ALL, H5S_ALL, dxpl_, p.data()), "cannot write dataset", name);
  });
}

std::vector<std::string> File::read_strings(hid_t parent, const std::string& name) const {
  return op([&] {
    if (!has_link(parent, name)) fail("missing dataset '" + name + "'");
    Id d(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset '" + name + "'"),
         H5Dclose);
    Id ftype(H5Dget_type(d), H5Tclose);
    Id space(H5Dget_space(d), H5Sclose);
    if (H5Tget_class(ftype) != H5T_STRING || H5Sget_simple_extent_ndims(space) != 1)
      fail("dataset '" + name + "' is not a list of strings");
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<std::string> out;
    if (n == 0) return out;
    const H5T_cset_t cset = H5Tget_cset(ftype);
    if (H5Tis_variable_str(ftype) > 0) {
      const Id t = string_type(true, 0, cset);
      std::vector<char*> p(n, nullptr);
      check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "cannot read dataset", name);
      for (char* s : p) out.emplace_back(s ? s : "");
#if H5_VERSION_GE(1, 12, 0)
      H5Treclaim(t, space, H5P_DEFAULT, p.data());
#else
      H5Dvlen_reclaim(t, space, H5P_DEFAULT, p.data());
#endif
      return out;
    }
    const std::size_t len = H5Tget_size(ftype);
    const Id t = string_type(false, len, cset);
    std::string buf(n * len, '\0');
    check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "cannot read dataset", name);
    for (std::size_t i = 0; i < n; ++i) {
      std::string s = buf.substr(i * len, len);
      out.push_back(s.substr(0, s.find('\0')));
    }
    return out;
  });
}

}  // namespace csph::h5
