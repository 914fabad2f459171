// Snapshots, checkpoints and the XDMF series (design.md section 6). Files are read back with the
// bare HDF5 C API, independently of the writer's wrapper.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "csph/io/checkpoint.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/io/snapshot.hpp"
#include "csph/io/xdmf.hpp"
#include "csph/version.hpp"

using namespace csph;
namespace fs = std::filesystem;

namespace {

struct TmpDir {
  fs::path path;
  TmpDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("csph_test_snapshot_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TmpDir() {
    std::error_code ec;
    if (!std::getenv("CSPH_KEEP_TMP")) fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// Deterministic values with full 53-bit mantissas (no text or float round trip survives them).
double value(int field, std::size_t i, int c) {
  return std::sin(1.1 * double(i) + 0.37 * field + 0.11 * c) * std::pow(10.0, field % 7 - 3) +
         1.0 / 3.0;
}

// n owned particles (plus ghosts), every enabled field filled, deviatoric_stress and damage on.
ParticleStore make_store(std::size_t n, std::size_t ghosts = 0) {
  ParticleStore ps;
  ps.enable(F::deviatoric_stress.index);
  ps.enable(F::damage.index);
  ps.resize_owned(n);
  ps.resize_ghosts(ghosts);
  for (int k = 0; k < kFieldCount; ++k) {
    if (!ps.enabled(k)) continue;
    const FieldType t = kFieldTable[k].type;
    const int nc = components(t);
    for (std::size_t i = 0; i < ps.rows(k); ++i) {  // ghost rows only in halo columns
      if (t == FieldType::i64)
        static_cast<std::int64_t*>(ps.data(k))[i] = 1'000'000'000'000 + 7 * std::int64_t(i);
      else if (t == FieldType::i32)
        static_cast<std::int32_t*>(ps.data(k))[i] = std::int32_t(i % 4);
      else
        for (int c = 0; c < nc; ++c) static_cast<double*>(ps.data(k))[i * nc + c] = value(k, i, c);
    }
  }
  if (n >= 3) {  // values that a careless conversion would lose
    ps[F::energy_rate][0] = -0.0;
    ps[F::energy_rate][1] = std::numeric_limits<double>::denorm_min();
    ps[F::energy_rate][2] = std::numeric_limits<double>::quiet_NaN();
  }
  return ps;
}

SnapshotMeta make_meta() {
  SnapshotMeta m;
  m.time = 32.4 + 1e-13;
  m.step = 12345;
  m.material_names = {"plexiglass", "pbx9404", "b4c_adjusted", "lead"};
  m.deck_toml = "[meta]\ntitle = \"Spherical shell, t in µs\"\n\n[run]\nt_end = 40.0\n";
  return m;
}

// A minimal XML reader: elements with attributes, nothing else (no text, comments, CDATA);
// throws on anything not well-formed (mismatched or unclosed tags, junk after the root).
struct Node {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<Node> kids;
  int count(const std::string& n) const {
    return int(std::count_if(kids.begin(), kids.end(), [&](const Node& k) { return k.name == n; }));
  }
};

Node parse_element(const std::string& s, std::size_t& p) {
  auto fail = [&](const char* why) {
    throw std::runtime_error(why + (" at " + std::to_string(p)));
  };
  auto name = [&] {
    const std::size_t b = p;
    while (p < s.size() && (std::isalnum(static_cast<unsigned char>(s[p])) || s[p] == '_')) ++p;
    if (p == b) fail("expected a name");
    return s.substr(b, p - b);
  };
  auto ws = [&] {
    while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
  };
  if (s.compare(p++, 1, "<") != 0) fail("expected <");
  Node n{name(), {}, {}};
  for (ws(); s.compare(p, 1, ">") != 0; ws()) {
    if (s.compare(p, 2, "/>") == 0) return p += 2, n;
    const std::string k = name();
    const std::size_t e = s.find('"', p + 2);
    if (s.compare(p, 2, "=\"") != 0 || e == std::string::npos) fail("bad attribute");
    n.attrs[k] = s.substr(p + 2, e - p - 2);
    p = e + 1;
  }
  for (++p;; ++p) {  // children and text up to the matching end tag
    p = s.find('<', p);
    if (p == std::string::npos) fail("unclosed element");
    if (s.compare(p, 2, "</") != 0) {
      n.kids.push_back(parse_element(s, p));
      --p;
      continue;
    }
    p += 2;
    if (name() != n.name || s.compare(p, 1, ">") != 0) fail("mismatched end tag");
    return ++p, n;
  }
}

Node parse_xml(const std::string& s) {
  std::size_t p = s.compare(0, 5, "<?xml") == 0 ? s.find("?>") + 2 : 0;
  p = s.find_first_not_of(" \n", p);
  Node root = parse_element(s, p);
  if (s.find_first_not_of(" \n", p) != std::string::npos) throw std::runtime_error("junk at end");
  return root;
}

// ---- bare HDF5 C API readers ---------------------------------------------------------------

struct Raw {
  std::vector<hsize_t> dims;
  H5T_class_t cls = H5T_NO_CLASS;
  std::size_t type_size = 0;
  std::vector<unsigned char> bytes;  // read as `mem`
};

Raw read_raw(hid_t file, const std::string& name, hid_t mem) {
  Raw r;
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (d < 0) return r;
  const hid_t s = H5Dget_space(d), t = H5Dget_type(d);
  r.dims.resize(H5Sget_simple_extent_ndims(s));
  H5Sget_simple_extent_dims(s, r.dims.data(), nullptr);
  r.cls = H5Tget_class(t);
  r.type_size = H5Tget_size(t);
  r.bytes.resize(H5Sget_simple_extent_npoints(s) * H5Tget_size(mem));
  EXPECT_GE(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.bytes.data()), 0) << name;
  H5Tclose(t);
  H5Sclose(s);
  H5Dclose(d);
  return r;
}

hid_t utf8_vl_string() {  // HDF5 converts no character sets: match the writer's
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

std::string string_attr(hid_t obj, const std::string& owner, const std::string& name) {
  const hid_t a = H5Aopen_by_name(obj, owner.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return "<missing>";
  const hid_t t = utf8_vl_string();
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

template <class T>
T scalar_attr(hid_t obj, const std::string& name, hid_t type) {
  T v{};
  const hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  H5Aread(a, type, &v);
  H5Aclose(a);
  return v;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class Fn>
void expect_input_error(Fn fn, const std::string& must_mention) {
  try {
    fn();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Snapshot, LayoutShapesValuesAndAttributes) {
  TmpDir dir;
  const std::size_t n = 300;
  const ParticleStore ps = make_store(n, 17);
  const SnapshotMeta meta = make_meta();
  const std::string path = dir / "snapshots/snap_000001.h5";
  write_snapshot(path, ps, meta);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(scalar_attr<double>(f, "time", H5T_NATIVE_DOUBLE), meta.time);
  EXPECT_EQ(scalar_attr<std::int64_t>(f, "step", H5T_NATIVE_INT64), meta.step);
  EXPECT_EQ(scalar_attr<std::int64_t>(f, "n_particles", H5T_NATIVE_INT64), std::int64_t(n));
  EXPECT_EQ(string_attr(f, ".", "csph_version"), build::version);
  EXPECT_EQ(string_attr(f, ".", "deck"), meta.deck_toml);
  EXPECT_EQ(string_attr(f, ".", "csph_file"), "snapshot");

  for (int k = 0; k < kFieldCount; ++k) {
    const FieldSpec& s = kFieldTable[k];
    const std::string name = "/particles/" + std::string(s.name);
    const bool expected = ps.enabled(k) && s.output;
    ASSERT_EQ(H5Lexists(f, name.c_str(), H5P_DEFAULT) > 0, expected) << name;
    if (!expected) continue;
    const int nc = components(s.type);
    const bool is_int = s.type == FieldType::i64 || s.type == FieldType::i32;
    const hid_t mem = s.type == FieldType::i64   ? H5T_NATIVE_INT64
                      : s.type == FieldType::i32 ? H5T_NATIVE_INT32
                                                 : H5T_NATIVE_DOUBLE;
    const Raw r = read_raw(f, name, mem);
    const std::vector<hsize_t> shape =
        nc == 1 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, hsize_t(nc)};
    EXPECT_EQ(r.dims, shape) << name;
    EXPECT_EQ(r.cls, is_int ? H5T_INTEGER : H5T_FLOAT) << name;
    EXPECT_EQ(r.type_size, s.type == FieldType::i32 ? 4u : 8u) << name;
    ASSERT_EQ(r.bytes.size(), n * element_bytes(s.type)) << name;
    EXPECT_EQ(0, std::memcmp(r.bytes.data(), ps.data(k), r.bytes.size())) << name;
    EXPECT_EQ(string_attr(f, name, "unit"), s.unit) << name;
  }
  // Row i of N x 3 / N x 6 is particle i, components in the order xx yy zz xy yz zx.
  const Raw dev = read_raw(f, "/particles/deviatoric_stress", H5T_NATIVE_DOUBLE);
  double row[6];
  std::memcpy(row, dev.bytes.data() + 77 * sizeof row, sizeof row);
  EXPECT_EQ(row[3], ps[F::deviatoric_stress][77].xy);
  EXPECT_EQ(row[5], ps[F::deviatoric_stress][77].zx);

  const hid_t vl = utf8_vl_string();
  const Raw names = read_raw(f, "/materials/names", vl);
  ASSERT_EQ(names.dims, std::vector<hsize_t>{4});
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(reinterpret_cast<char* const*>(names.bytes.data())[i], meta.material_names[i]);
  const hid_t space = H5Screate_simple(1, names.dims.data(), nullptr);
  H5Dvlen_reclaim(vl, space, H5P_DEFAULT, const_cast<unsigned char*>(names.bytes.data()));
  H5Sclose(space);
  H5Tclose(vl);
  H5Fclose(f);
}

TEST(Snapshot, OverwriteAndReadBack) {
  TmpDir dir;
  const std::string path = dir / "snap.h5";
  write_snapshot(path, make_store(10), make_meta());
  const ParticleStore ps = make_store(250, 5);
  write_snapshot(path, ps, make_meta());  // replaces the first one
  ParticleStore back;
  back.resize_owned(999);
  const SnapshotMeta m = read_snapshot(path, back);
  EXPECT_EQ(back.n_owned(), 250u);
  EXPECT_TRUE(back.enabled(F::deviatoric_stress));
  EXPECT_FALSE(back.enabled(F::temperature));
  EXPECT_EQ(m.material_names, make_meta().material_names);
  EXPECT_EQ(0, std::memcmp(back[F::velocity].data(), ps[F::velocity].data(), 250 * 24));
  for (const Vec3& a : back[F::acceleration]) EXPECT_EQ(norm2(a), 0.0);  // not in snapshots
}

TEST(Snapshot, ReadsASlabOfRows) {
  TmpDir dir;
  const std::string path = dir / "snap.h5";
  const ParticleStore ps = make_store(250);
  write_snapshot(path, ps, make_meta());
  ParticleStore back;
  read_snapshot(path, back, par::Comm(), [](std::uint64_t n) { return h5::RowSlab{37, 100, n}; });
  ASSERT_EQ(back.n_owned(), 100u);
  EXPECT_EQ(0, std::memcmp(back[F::velocity].data(), ps[F::velocity].data() + 37, 100 * 24));
  EXPECT_EQ(0, std::memcmp(back[F::id].data(), ps[F::id].data() + 37, 100 * 8));
  EXPECT_THROW(read_snapshot(path, back, par::Comm(),
                             [](std::uint64_t n) {
                               return h5::RowSlab{200, 51, n};
                             }),
               InputError);
}

TEST(Snapshot, EvenSlabsSplitTheRowsContiguously) {
  for (std::uint64_t n : {0u, 1u, 7u, 250u, 1001u})
    for (int p = 1; p <= 5; ++p) {
      std::uint64_t next = 0, lo = n, hi = 0;
      for (int r = 0; r < p; ++r) {
        const h5::RowSlab s = even_slab(n, r, p);
        EXPECT_EQ(s.offset, next) << n << " " << p << " " << r;
        EXPECT_EQ(s.global, n);
        next += s.local;
        lo = std::min(lo, s.local);
        hi = std::max(hi, s.local);
      }
      EXPECT_EQ(next, n);
      EXPECT_LE(hi - lo, 1u);
    }
}

TEST(Snapshot, EmptyStore) {
  TmpDir dir;
  ParticleStore ps;
  write_snapshot(dir / "empty.h5", ps, SnapshotMeta{});
  write_checkpoint(dir / "empty_ckpt.h5", ps, SnapshotMeta{}, CheckpointState{});
  ParticleStore back;
  back.resize_owned(4);
  const LoadedCheckpoint c = read_checkpoint(dir / "empty_ckpt.h5", back);
  EXPECT_EQ(back.size(), 0u);
  EXPECT_TRUE(c.meta.material_names.empty());
}

TEST(Snapshot, WriteFailureIsRuntimeFailure) {
  TmpDir dir;
  std::ofstream(dir / "plain_file") << "x";
  EXPECT_THROW(write_snapshot(dir / "plain_file/snap.h5", make_store(3), make_meta()),
               RuntimeFailure);
}

TEST(Snapshot, FailedWriteLeavesPreviousFileIntact) {
  TmpDir dir;
  const std::string path = dir / "snap.h5";
  write_snapshot(path, make_store(12), make_meta());
  EXPECT_THROW(h5::write_atomically(path,
                                    [](h5::File& f) {
                                      f.create_group(f.root(), "half_written");
                                      throw RuntimeFailure("interrupted");
                                    }),
               RuntimeFailure);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  ParticleStore back;
  read_snapshot(path, back);
  EXPECT_EQ(back.n_owned(), 12u);
}

TEST(Checkpoint, RoundTripIsBitwise) {
  TmpDir dir;
  const std::size_t n = 321;
  const ParticleStore ps = make_store(n, 9);
  const SnapshotMeta meta = make_meta();
  CheckpointState st;
  st.scalars = {{"time", 32.4 + 1e-13}, {"dt", 0.1 + 0.2}, {"tiny", 1e-310}, {"neg_zero", -0.0}};
  st.integers = {{"step", 12345}, {"next_id", 1'000'000'000'321}, {"snapshot_index", -3}};
  st.strings = {{"probes", R"({"p0": {"particle": 17, "last": 1.5}})"}, {"empty", ""}};
  const std::string path = dir / "checkpoints/ckpt_000002.h5";
  write_checkpoint(path, ps, meta, st);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  ParticleStore back;
  const LoadedCheckpoint c = read_checkpoint(path, back);
  ASSERT_EQ(back.n_owned(), n);
  ASSERT_EQ(back.size(), n);
  int checked = 0;
  for (int k = 0; k < kFieldCount; ++k) {
    const FieldSpec& s = kFieldTable[k];
    if (!ps.enabled(k) || !(s.role == Role::evolved || s.role == Role::rate ||
                            s.role == Role::list || s.role == Role::carried || s.output))
      continue;
    ASSERT_TRUE(back.enabled(k)) << s.name;
    EXPECT_EQ(0, std::memcmp(back.data(k), ps.data(k), n * element_bytes(s.type))) << s.name;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  EXPECT_FALSE(back.enabled(F::temperature));  // not enabled when written
  EXPECT_TRUE(std::isnan(back[F::energy_rate][2]));
  EXPECT_TRUE(std::signbit(back[F::energy_rate][0]));

  EXPECT_EQ(c.meta.time, meta.time);
  EXPECT_EQ(c.meta.step, meta.step);
  EXPECT_EQ(c.meta.material_names, meta.material_names);
  EXPECT_EQ(c.meta.deck_toml, meta.deck_toml);
  ASSERT_EQ(c.state.scalars.size(), st.scalars.size());
  for (const auto& [k, v] : st.scalars)
    EXPECT_EQ(0, std::memcmp(&c.state.scalars.at(k), &v, sizeof v)) << k;
  EXPECT_EQ(c.state.integers, st.integers);
  EXPECT_EQ(c.state.strings, st.strings);
}

TEST(Checkpoint, BadFilesThrowInputError) {
  TmpDir dir;
  ParticleStore ps;
  const std::string missing = dir / "nope.h5";
  expect_input_error([&] { read_checkpoint(missing, ps); }, missing);

  const std::string text = dir / "text.h5";
  std::ofstream(text) << "not hdf5 at all\n";
  expect_input_error([&] { read_checkpoint(text, ps); }, text);

  const std::string snap = dir / "snap.h5";
  write_snapshot(snap, make_store(20), make_meta());
  expect_input_error([&] { read_checkpoint(snap, ps); }, "not a csph checkpoint");

  const std::string other = dir / "other.h5";  // valid HDF5, not written by csph
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  expect_input_error([&] { read_checkpoint(other, ps); }, other);
  expect_input_error([&] { read_snapshot(other, ps); }, "not a csph snapshot");
  EXPECT_EQ(ps.size(), 0u);
}

TEST(Checkpoint, CarriedFieldsOnlyInCheckpoints) {
  // strain_rate (role carried) goes into checkpoints, not snapshots; the file table says so.
  EXPECT_TRUE(io_detail::writes_field(F::strain_rate.index, io_detail::FileKind::checkpoint));
  EXPECT_FALSE(io_detail::writes_field(F::strain_rate.index, io_detail::FileKind::snapshot));
  EXPECT_FALSE(
      io_detail::writes_field(F::pressure_gradient.index, io_detail::FileKind::checkpoint));
  TmpDir dir;
  const std::string ck = dir / "ckpt.h5", snap = dir / "snap.h5";
  write_checkpoint(ck, make_store(10), make_meta(), CheckpointState{});
  write_snapshot(snap, make_store(10), make_meta());
  const hid_t fc = H5Fopen(ck.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t fs_ = H5Fopen(snap.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GT(H5Lexists(fc, "/particles/strain_rate", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Lexists(fs_, "/particles/strain_rate", H5P_DEFAULT), 0);
  H5Fclose(fc);
  H5Fclose(fs_);
}

TEST(Checkpoint, OlderExplosiveFieldsTakeTheirDefault) {
  TmpDir dir;
  const std::string path = dir / "ckpt_old_he.h5";
  ParticleStore he = make_store(12);
  for (const FieldRef<double> f : {F::reaction_time, F::lighting_time}) {
    he.enable(f.index);
    std::ranges::fill(he[f], 0.25);
  }
  write_checkpoint(path, he, make_meta(), CheckpointState{});
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Ldelete(f, "/particles/reaction_time", H5P_DEFAULT), 0);
  ASSERT_GE(H5Ldelete(f, "/particles/lighting_time", H5P_DEFAULT), 0);
  H5Fclose(f);
  ParticleStore back;
  back.enable(F::reaction_time.index);
  back.enable(F::lighting_time.index);
  const LoadedCheckpoint c = read_checkpoint(path, back);
  ASSERT_EQ(back.n_owned(), 12u);
  for (const FieldRef<double> fr : {F::reaction_time, F::lighting_time})
    for (double v : back[fr]) EXPECT_EQ(v, -1.0) << kFieldTable[fr.index].name;
  EXPECT_EQ(c.defaulted, (std::vector<int>{F::lighting_time.index, F::reaction_time.index}));
  // A field without a default is still required.
  EXPECT_FALSE(io_detail::checkpoint_default(F::specific_energy.index).has_value());
}

TEST(Checkpoint, MissingRequiredFieldThrowsInputError) {
  TmpDir dir;
  for (const char* field : {"velocity", "density_rate", "deviatoric_stress"}) {
    const std::string path = dir / (std::string("ckpt_") + field + ".h5");
    write_checkpoint(path, make_store(30), make_meta(), CheckpointState{});
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(H5Ldelete(f, ("/particles/" + std::string(field)).c_str(), H5P_DEFAULT), 0);
    H5Fclose(f);
    ParticleStore ps;
    if (std::string(field) == "deviatoric_stress") {
      // An on-demand field is required only where the caller has enabled it.
      EXPECT_NO_THROW(read_checkpoint(path, ps));
      ParticleStore solid;
      solid.enable(F::deviatoric_stress.index);
      expect_input_error([&] { read_checkpoint(path, solid); }, field);
    } else {
      expect_input_error([&] { read_checkpoint(path, ps); }, field);
    }
  }
}

TEST(Xdmf, ElementsPathsAndWellFormed) {
  TmpDir dir;
  const ParticleStore ps = make_store(300);
  XdmfSeries series(dir / "snapshots.xdmf");
  series.add("snapshots/snap_000000.h5", 0.0, 300, ps);
  series.add("snapshots/snap_000001.h5", 32.4, 300, ps);
  series.write();
  EXPECT_FALSE(fs::exists(dir / "snapshots.xdmf.tmp"));
  const std::string x = read_text(dir / "snapshots.xdmf");

  for (const char* s :
       {"<Xdmf Version=\"3.0\"", "GridType=\"Collection\" CollectionType=\"Temporal\"",
        "<Time Value=\"32.4\"/>", "TopologyType=\"Polyvertex\" NumberOfElements=\"300\"",
        "<Geometry GeometryType=\"XYZ\">",
        "Dimensions=\"300 3\">snapshots/snap_000001.h5:/particles/position</DataItem>",
        "<Attribute Name=\"deviatoric_stress\" AttributeType=\"Tensor6\" Center=\"Node\">",
        "Dimensions=\"300 6\">snapshots/snap_000000.h5:/particles/deviatoric_stress<",
        "NumberType=\"Int\" Precision=\"8\" "
        "Dimensions=\"300\">snapshots/snap_000000.h5:/particles/id<",
        "NumberType=\"Int\" Precision=\"4\" Dimensions=\"300\">snapshots/snap_000000.h5:/particles/"
        "material<",
        "AttributeType=\"Vector\" Center=\"Node\">", "NumberType=\"Float\" Precision=\"8\""})
    EXPECT_NE(x.find(s), std::string::npos) << s;
  EXPECT_EQ(x.find("/particles/acceleration"), std::string::npos);  // output = false
  EXPECT_EQ(x.find("/particles/temperature"), std::string::npos);   // not enabled
  EXPECT_EQ(x.find("Name=\"position\""), std::string::npos);        // geometry, not attribute

  const Node root = parse_xml(x);
  ASSERT_EQ(root.name, "Xdmf");
  ASSERT_EQ(root.kids.size(), 1u);
  const Node& coll = root.kids[0].kids.at(0);
  EXPECT_EQ(coll.attrs.at("CollectionType"), "Temporal");
  ASSERT_EQ(coll.kids.size(), 2u);
  int n_out = 0;
  for (int k = 0; k < kFieldCount; ++k)
    n_out += ps.enabled(k) && kFieldTable[k].output && !kFieldTable[k].is_position();
  for (const auto& g : coll.kids) {
    EXPECT_EQ(g.attrs.at("GridType"), "Uniform");
    EXPECT_EQ(g.count("Attribute"), n_out);
    EXPECT_EQ(g.count("Time"), 1);
    EXPECT_EQ(g.count("Topology"), 1);
    EXPECT_EQ(g.count("Geometry"), 1);
  }
  EXPECT_EQ(coll.kids[1].kids[0].attrs.at("Value"), "32.4");
  EXPECT_THROW(parse_xml("<a><b></a></b>"), std::runtime_error);  // the checker checks
  EXPECT_THROW(parse_xml("<a x=\"1\"><b/>"), std::runtime_error);
}

TEST(Xdmf, LoadExistingKeepsEarlierEntriesAndAppends) {
  TmpDir dir;
  const ParticleStore ps = make_store(50);
  const std::string path = dir / "snapshots.xdmf";
  {
    XdmfSeries s(path);
    for (int i = 0; i < 4; ++i)
      s.add("snapshots/snap_00000" + std::to_string(i) + ".h5", 2.0 * i, 50, ps);
    s.write();
  }
  const std::string before = read_text(path);
  XdmfSeries s(path);
  s.load_existing(1e300);
  s.write();
  EXPECT_EQ(read_text(path), before);  // a load + write round trip changes nothing

  s.load_existing(4.0);  // restart from t = 4: keep 0, 2, 4
  ASSERT_EQ(s.size(), 3u);
  s.add("snapshots/snap_000009.h5", 5.0, 50, ps);
  s.write();
  const Node root = parse_xml(read_text(path));
  const auto& grids = root.kids.at(0).kids.at(0).kids;
  ASSERT_EQ(grids.size(), 4u);
  EXPECT_EQ(grids[2].kids[0].attrs.at("Value"), "4");
  EXPECT_EQ(grids[3].kids[0].attrs.at("Value"), "5");
  EXPECT_EQ(grids[3].attrs.at("Name"), "snap_000009");

  XdmfSeries fresh(dir / "none.xdmf");
  fresh.load_existing(10.0);
  EXPECT_EQ(fresh.size(), 0u);
  std::ofstream(dir / "bad.xdmf") << "<html/>";
  XdmfSeries bad(dir / "bad.xdmf");
  EXPECT_THROW(bad.load_existing(10.0), InputError);
}

TEST(Xdmf, MatchesHdf5FilesPerCheckScript) {
  const fs::path script =
      fs::path(__FILE__).parent_path().parent_path().parent_path() / "scripts" / "check_xdmf.py";
  if (!fs::exists(script) || !fs::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs /usr/bin/python3 with h5py and " << script;
  TmpDir dir;
  XdmfSeries series(dir / "snapshots.xdmf");
  for (int i = 0; i < 3; ++i) {
    const ParticleStore ps = make_store(40 + 10 * i);
    SnapshotMeta meta = make_meta();
    meta.time = 1.5 * i;
    char name[64];
    std::snprintf(name, sizeof name, "snapshots/snap_%06d.h5", i);
    write_snapshot(dir / name, ps, meta);
    series.add(name, meta.time, ps.n_owned(), ps);
  }
  series.write();
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + dir.path.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}
