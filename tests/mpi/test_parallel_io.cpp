// Parallel HDF5 snapshots and checkpoints (docs/parallel.md, I/O), at 1, 2 and 4 ranks: a file
// written by every rank of the world is read back by a smaller group (MPI_Comm_split) and by one
// serial process, row by row through the particle ids; a parallel file and a serial file of the
// same particles hold the same datasets; a failure on one rank is an exception on every rank.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "csph/io/checkpoint.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/io/snapshot.hpp"
#include "csph/parallel/comm.hpp"

using namespace csph;
using csph::par::Comm;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kIdBase = 1'000'000'000'000;

// A directory every rank sees, made by the root; removed by the root at the end of the test.
struct SharedDir {
  fs::path path;
  SharedDir() {
    const Comm& c = Comm::world();
    std::string p;
    if (c.root()) {
      static int counter = 0;
      p = (fs::temp_directory_path() /
           ("csph_test_pio_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
              .string();
      fs::remove_all(p);
      fs::create_directories(p);
    }
    path = c.broadcast(p, 0);
  }
  ~SharedDir() {
    Comm::world().barrier();
    std::error_code ec;
    if (Comm::world().root() && !std::getenv("CSPH_KEEP_TMP")) fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// Full 53-bit mantissas, a function of the particle's global index g only.
double value(int field, std::int64_t g, int c) {
  return std::sin(1.1 * double(g) + 0.37 * field + 0.11 * c) * std::pow(10.0, field % 7 - 3) +
         1.0 / 3.0;
}

// Particles [first, first + n) of the global order, every enabled field filled from value().
ParticleStore make_block(std::int64_t first, std::size_t n) {
  ParticleStore ps;
  ps.enable(F::deviatoric_stress.index);
  ps.enable(F::damage.index);
  ps.resize_owned(n);
  for (int k = 0; k < kFieldCount; ++k) {
    if (!ps.enabled(k)) continue;
    const FieldType t = kFieldTable[k].type;
    const int nc = components(t);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t g = first + std::int64_t(i);
      if (t == FieldType::i64)
        static_cast<std::int64_t*>(ps.data(k))[i] = kIdBase + 7 * g;
      else if (t == FieldType::i32)
        static_cast<std::int32_t*>(ps.data(k))[i] = std::int32_t(g % 4);
      else
        for (int c = 0; c < nc; ++c) static_cast<double*>(ps.data(k))[i * nc + c] = value(k, g, c);
    }
  }
  return ps;
}

// Rank r of the world owns 40 + 23 r particles; rank 1 owns none (an empty slab in every
// collective write).
std::size_t owned_by(int r) {
  return r == 1 ? 0 : std::size_t(40 + 23 * r);
}

SnapshotMeta make_meta() {
  SnapshotMeta m;
  m.time = 12.5 + 1e-13;
  m.step = 321;
  m.material_names = {"plexiglass", "pbx9404", "b4c", "lead"};
  m.deck_toml = "[meta]\ntitle = \"parallel I/O, t in µs\"\n";
  return m;
}

CheckpointState make_state() {
  CheckpointState st;
  st.scalars = {{"time", 12.5 + 1e-13}, {"removed_mass", 0.25}, {"wall_ix", -1.0 / 3.0}};
  st.integers = {{"step", 321}, {"removed_count", 17}};
  st.strings = {{"probes", "12 0.5 "}, {"detonators", "1 2.5 0.1 4 0 "}};
  return st;
}

// Every row of `ps` is the particle its id names, bit for bit, in every field `kind` writes;
// returns the ids.
std::vector<std::int64_t> check_rows(const ParticleStore& ps, io_detail::FileKind kind) {
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const std::int64_t id = ps[F::id][i];
    const std::int64_t g = (id - kIdBase) / 7;
    EXPECT_EQ(id, kIdBase + 7 * g);
    ids.push_back(id);
    for (int k = 0; k < kFieldCount; ++k) {
      if (!ps.enabled(k) || !io_detail::writes_field(k, kind)) continue;
      const FieldType t = kFieldTable[k].type;
      const int nc = components(t);
      if (t == FieldType::i32) {
        EXPECT_EQ(static_cast<const std::int32_t*>(ps.data(k))[i], g % 4);
      } else if (t == FieldType::f64 || t == FieldType::vec3 || t == FieldType::sym6) {
        for (int c = 0; c < nc; ++c) {
          const double want = value(k, g, c);
          const double got = static_cast<const double*>(ps.data(k))[i * nc + c];
          EXPECT_EQ(0, std::memcmp(&want, &got, sizeof want))
              << kFieldTable[k].name << " id " << id << " component " << c;
        }
      }
    }
  }
  return ids;
}

// Writes the world's particles, rank r's block at the sum of the blocks below it.
std::int64_t world_total() {
  std::int64_t n = 0;
  for (int r = 0; r < Comm::world().size(); ++r) n += std::int64_t(owned_by(r));
  return n;
}
ParticleStore world_block() {
  const Comm& c = Comm::world();
  std::int64_t first = 0;
  for (int r = 0; r < c.rank(); ++r) first += std::int64_t(owned_by(r));
  return make_block(first, owned_by(c.rank()));
}

// Every rank of `c` reads `path`; the group together holds each of the world's particles once.
void read_in_group(const Comm& c, const std::string& path, bool checkpoint) {
  ParticleStore back;
  if (checkpoint) {
    const LoadedCheckpoint ck = read_checkpoint(path, back, c);
    EXPECT_EQ(ck.state.scalars, make_state().scalars);
    EXPECT_EQ(ck.state.integers, make_state().integers);
    EXPECT_EQ(ck.state.strings, make_state().strings);
    EXPECT_EQ(ck.meta.material_names, make_meta().material_names);
  } else {
    const SnapshotMeta m = read_snapshot(path, back, c);
    EXPECT_EQ(m.step, make_meta().step);
    EXPECT_EQ(m.deck_toml, make_meta().deck_toml);
    EXPECT_EQ(m.material_names, make_meta().material_names);
  }
  const auto kind = checkpoint ? io_detail::FileKind::checkpoint : io_detail::FileKind::snapshot;
  const std::vector<std::int64_t> ids = check_rows(back, kind);
  const std::int64_t total = world_total();
  // The even split: contiguous, and the counts differ by at most one.
  const h5::RowSlab want = even_slab(std::uint64_t(total), c.rank(), c.size());
  ASSERT_EQ(ids.size(), want.local);
  for (std::size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(ids[i], kIdBase + 7 * std::int64_t(want.offset + i));
  EXPECT_EQ(c.sum(std::int64_t(ids.size())), total);
}

}  // namespace

TEST(ParallelIo, WrittenByEveryRankReadByFewerRanksRowByRow) {
  const Comm& world = Comm::world();
  const SharedDir dir;
  const ParticleStore ps = world_block();
  write_snapshot(dir / "snap.h5", ps, make_meta(), world);
  write_checkpoint(dir / "ckpt.h5", ps, make_meta(), make_state(), world);
  EXPECT_FALSE(fs::exists(dir / "snap.h5.tmp"));

  // The same rank count: every rank gets its own rows back from the checkpoint (rank_rows).
  {
    ParticleStore back;
    read_checkpoint(dir / "ckpt.h5", back, world);
    ASSERT_EQ(back.n_owned(), ps.n_owned());
    const std::vector<std::int64_t> ids = check_rows(back, io_detail::FileKind::checkpoint);
    for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], ps[F::id][i]);
  }
  // Half the ranks (at least one), as a group of their own.
  const int q = std::max(1, world.size() / 2);
  MPI_Comm sub = MPI_COMM_NULL;
  MPI_Comm_split(world.raw(), world.rank() < q ? 0 : MPI_UNDEFINED, world.rank(), &sub);
  if (sub != MPI_COMM_NULL) {
    const Comm group(sub);
    EXPECT_EQ(group.size(), q);
    read_in_group(group, dir / "snap.h5", false);
    read_in_group(group, dir / "ckpt.h5", true);
    MPI_Comm_free(&sub);
  }
  // One serial process (no MPI in the file layer at all).
  if (world.root()) {
    read_in_group(Comm(), dir / "snap.h5", false);
    read_in_group(Comm(), dir / "ckpt.h5", true);
  }
}

namespace {

// Raw bytes of every attribute of `obj` (name -> type class and bytes; strings as text).
std::map<std::string, std::string> attrs_of(const h5::File& f, hid_t obj) {
  std::map<std::string, std::string> out;
  for (const auto& name : f.attr_names(obj)) {
    const hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    const H5T_class_t cls = H5Tget_class(t);
    H5Tclose(t);
    H5Aclose(a);
    if (cls == H5T_STRING) {
      out[name] = "s:" + f.read_attr_string(obj, name);
    } else if (cls == H5T_FLOAT) {
      const double v = f.read_attr_f64(obj, name);
      out[name] = "f:" + std::string(reinterpret_cast<const char*>(&v), sizeof v);
    } else {
      out[name] = "i:" + std::to_string(f.read_attr_i64(obj, name));
    }
  }
  return out;
}

struct Dataset {
  std::vector<std::uint64_t> dims;
  hid_t type_class = -1;
  std::size_t type_size = 0;
  std::string bytes;
  std::map<std::string, std::string> attrs;
  bool operator==(const Dataset&) const = default;
};

// Every dataset of /particles: shape, stored type, raw bytes and attributes.
std::map<std::string, Dataset> datasets_of(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  const h5::Id g = f.open_group(f.root(), "particles");
  std::map<std::string, Dataset> out;
  for (int k = 0; k < kFieldCount; ++k) {
    const std::string name(kFieldTable[k].name);
    const h5::DatasetInfo info = f.dataset_info(g, name);
    if (!info.exists) continue;
    Dataset d;
    d.dims = info.dims;
    d.type_size = info.type_size;
    const hid_t ds = H5Dopen2(g, name.c_str(), H5P_DEFAULT);
    const hid_t t = H5Dget_type(ds);
    d.type_class = H5Tget_class(t);
    std::size_t n = info.type_size;
    for (auto x : info.dims) n *= x;
    d.bytes.assign(n, '\0');
    if (n > 0) {
      EXPECT_GE(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.bytes.data()), 0);
    }
    d.attrs = attrs_of(f, ds);
    H5Tclose(t);
    H5Dclose(ds);
    out[name] = d;
  }
  return out;
}

}  // namespace

TEST(ParallelIo, ParallelFileHoldsTheSerialFilesDatasets) {
  const Comm& world = Comm::world();
  const SharedDir dir;
  write_checkpoint(dir / "par.h5", world_block(), make_meta(), make_state(), world);
  if (!world.root()) return;
  write_checkpoint(dir / "ser.h5", make_block(0, std::size_t(world_total())), make_meta(),
                   make_state());
  const auto par = datasets_of(dir / "par.h5"), ser = datasets_of(dir / "ser.h5");
  const ParticleStore one = make_block(0, 1);
  std::size_t fields = 0;
  for (int k = 0; k < kFieldCount; ++k)
    fields += one.enabled(k) && io_detail::writes_field(k, io_detail::FileKind::checkpoint);
  EXPECT_EQ(ser.size(), fields);
  ASSERT_EQ(par.size(), ser.size());
  for (const auto& [name, d] : ser) {
    ASSERT_TRUE(par.count(name)) << name;
    EXPECT_TRUE(par.at(name) == d) << name;
  }
  const h5::File fp = h5::File::open_read(dir / "par.h5"),
                 fs_ = h5::File::open_read(dir / "ser.h5");
  EXPECT_EQ(attrs_of(fp, fp.root()), attrs_of(fs_, fs_.root()));
  const h5::Id mp = fp.open_group(fp.root(), "materials"),
               ms = fs_.open_group(fs_.root(), "materials");
  EXPECT_EQ(fp.read_strings(mp, "names"), fs_.read_strings(ms, "names"));
  for (const char* grp : {"scalars", "integers", "strings"}) {
    const h5::Id sp = fp.open_group(fp.open_group(fp.root(), "state"), grp);
    const h5::Id ss = fs_.open_group(fs_.open_group(fs_.root(), "state"), grp);
    EXPECT_EQ(attrs_of(fp, sp), attrs_of(fs_, ss)) << grp;
  }
}

namespace {

// `fn` must throw on every rank (of type E), and every rank must get the same message.
template <class E, class Fn>
void expect_everywhere(Fn fn, const std::string& contains) {
  std::string msg;
  try {
    fn();
    ADD_FAILURE() << "no exception on rank " << Comm::world().rank();
  } catch (const E& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find(contains), std::string::npos) << msg;
  EXPECT_EQ(Comm::world().broadcast(msg, 0), msg);
}

}  // namespace

TEST(ParallelIo, FailureOnOneRankIsAnExceptionOnEveryRank) {
  const Comm& world = Comm::world();
  const int last = world.size() - 1;
  const SharedDir dir;
  const ParticleStore ps = world_block();

  // An unwritable place: the root cannot make the directory.
  expect_everywhere<RuntimeFailure>(
      [&] { write_snapshot("/dev/null/sub/snap.h5", ps, make_meta(), world); }, "/dev/null/sub");

  // The caller's code fails on the last rank between two writes while the others go on.
  const std::string p = dir / "half.h5";
  expect_everywhere<RuntimeFailure>(
      [&] {
        h5::write_atomically(
            p,
            [&](h5::File& f) {
              io_detail::write_particle_file(f, ps, make_meta(), io_detail::FileKind::snapshot);
              if (world.rank() == last) throw std::runtime_error("disk gone on the last rank");
              const h5::Id g = f.create_group(f.root(), "extra");
              f.write_attr(g, "more", 1.0);
            },
            world);
      },
      "disk gone on the last rank");
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p + ".tmp"));

  // A bad slab on the last rank only, inside a dataset write.
  expect_everywhere<RuntimeFailure>(
      [&] {
        h5::write_atomically(
            p,
            [&](h5::File& f) {
              const double v[2] = {1, 2};
              const auto r = std::uint64_t(world.rank());
              const std::uint64_t n = std::uint64_t(world.size());
              f.write_rows(f.root(), "x", h5::Elem::f64, 1, v,
                           {r, world.rank() == last ? 2u : 1u, n});
            },
            world);
      },
      "bad row slab");
  EXPECT_FALSE(fs::exists(p));

  // Checkpoint state with a key only the last rank has (its attributes would differ).
  if (world.size() > 1) {
    CheckpointState st = make_state();
    if (world.rank() == last) st.integers["only_here"] = 1;
    expect_everywhere<RuntimeFailure>(
        [&] { write_checkpoint(dir / "keys.h5", ps, make_meta(), st, world); }, "keys differ");
    EXPECT_FALSE(fs::exists(dir / "keys.h5"));
  }

  // Reading: a missing file, and a slab out of range on the last rank only.
  expect_everywhere<InputError>(
      [&] {
        ParticleStore back;
        read_snapshot(dir / "missing.h5", back, world);
      },
      "missing.h5");
  write_snapshot(dir / "good.h5", ps, make_meta(), world);
  expect_everywhere<InputError>(
      [&] {
        ParticleStore back;
        read_snapshot(dir / "good.h5", back, world, [&](std::uint64_t g) {
          return h5::RowSlab{0, world.rank() == last ? g + 1 : g, g};
        });
      },
      "cannot read rows");
  // The group is still in step: a collective write afterwards succeeds.
  EXPECT_NO_THROW(write_snapshot(dir / "after.h5", ps, make_meta(), world));
}

TEST(ParallelIo, AttributesTakeRankZerosValue) {
  const Comm& world = Comm::world();
  const SharedDir dir;
  const std::string p = dir / "attr.h5";
  const auto write = [&] {
    h5::write_atomically(
        p, [&](h5::File& f) { f.write_attr(f.root(), "rank", std::int64_t{world.rank()}); }, world);
  };
#ifdef NDEBUG
  write();
  if (world.root()) {
    const h5::File f = h5::File::open_read(p);
    EXPECT_EQ(f.read_attr_i64(f.root(), "rank"), 0);
  }
#else
  // A debug build names the missing reduction instead.
  if (world.size() == 1)
    EXPECT_NO_THROW(write());
  else
    expect_everywhere<RuntimeFailure>(write, "'rank' differs between ranks");
#endif
}
