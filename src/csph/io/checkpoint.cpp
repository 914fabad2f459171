#include "csph/io/checkpoint.hpp"

#include "csph/io/hdf5_file.hpp"

namespace csph {

namespace {

// Every rank must write the same attributes in the same order (parallel HDF5 metadata).
void check_keys(const h5::File& f, const CheckpointState& st) {
  if (!f.parallel()) return;
  std::string keys;
  for (const auto& [k, v] : st.scalars) keys += k + '\n';
  for (const auto& [k, v] : st.integers) keys += k + '\n';
  for (const auto& [k, v] : st.strings) keys += k + '\n';
  if (f.comm().broadcast(keys, 0) != keys)
    f.fail("checkpoint state keys differ between ranks (rank " + std::to_string(f.comm().rank()) +
           ")");
}

// The slabs of the writing ranks, if this group has as many.
h5::RowSlab own_rows(const h5::File& f, const h5::Id& state, std::uint64_t global) {
  const par::Comm& c = f.comm();
  const auto p = static_cast<std::uint64_t>(c.size());
  const h5::DatasetInfo info = f.dataset_info(state, "rank_rows");
  if (!info.exists || info.dims != std::vector<std::uint64_t>{p} || !info.is_integer)
    return even_slab(global, c.rank(), c.size());
  std::vector<std::int64_t> rows(p);
  f.read_rows(state, "rank_rows", h5::Elem::i64, 1, rows.data(), h5::RowSlab::serial(p));
  std::uint64_t off = 0, sum = 0;
  for (std::uint64_t r = 0; r < p; ++r) {
    if (rows[r] < 0) f.fail("negative rank_rows");
    if (r < static_cast<std::uint64_t>(c.rank())) off += std::uint64_t(rows[r]);
    sum += std::uint64_t(rows[r]);
  }
  if (sum != global) return even_slab(global, c.rank(), c.size());
  return {off, std::uint64_t(rows[std::size_t(c.rank())]), global};
}

}  // namespace

void write_checkpoint(const std::string& path, const ParticleStore& ps, const SnapshotMeta& meta,
                      const CheckpointState& st, const par::Comm& comm) {
  const auto body = [&](h5::File& f) {
    check_keys(f, st);
    io_detail::write_particle_file(f, ps, meta, io_detail::FileKind::checkpoint);
    const h5::Id state = f.create_group(f.root(), "state");
    const h5::Id scalars = f.create_group(state, "scalars");
    for (const auto& [k, v] : st.scalars) f.write_attr(scalars, k, v);
    const h5::Id integers = f.create_group(state, "integers");
    for (const auto& [k, v] : st.integers) f.write_attr(integers, k, v);
    const h5::Id strings = f.create_group(state, "strings");
    for (const auto& [k, v] : st.strings) f.write_attr(strings, k, v);
    const std::int64_t mine = static_cast<std::int64_t>(ps.n_owned());
    const auto p = static_cast<std::uint64_t>(f.comm().size());
    f.write_rows(state, "rank_rows", h5::Elem::i64, 1, &mine,
                 {static_cast<std::uint64_t>(f.comm().rank()), 1, p});
  };
  h5::write_atomically(path, body, comm, [&](h5::File& f) { io_detail::write_materials(f, meta); });
}

namespace {
LoadedCheckpoint read_from(const h5::File& f, ParticleStore& ps, const SlabOf& slab_of) {
  LoadedCheckpoint out;
  // Kind and state first, so that `ps` is left untouched when the file is no checkpoint.
  if (!f.has_attr(f.root(), "csph_file") ||
      f.read_attr_string(f.root(), "csph_file") != "checkpoint")
    f.fail("not a csph checkpoint");
  const h5::Id state = f.open_group(f.root(), "state");
  const h5::Id scalars = f.open_group(state, "scalars");
  const h5::Id integers = f.open_group(state, "integers");
  const h5::Id strings = f.open_group(state, "strings");
  for (const auto& k : f.attr_names(scalars)) out.state.scalars[k] = f.read_attr_f64(scalars, k);
  for (const auto& k : f.attr_names(integers)) out.state.integers[k] = f.read_attr_i64(integers, k);
  for (const auto& k : f.attr_names(strings)) out.state.strings[k] = f.read_attr_string(strings, k);
  SlabOf slab = slab_of;
  if (!slab && f.parallel()) slab = [&](std::uint64_t n) { return own_rows(f, state, n); };
  out.meta = io_detail::read_particle_file(f, ps, true, slab, &out.defaulted);
  return out;
}
}  // namespace

LoadedCheckpoint read_checkpoint(const std::string& path, ParticleStore& ps, const par::Comm& comm,
                                 const SlabOf& slab_of) {
  const h5::File f = h5::File::open_read(path, comm);
  LoadedCheckpoint out;
  f.guard([&] { out = read_from(f, ps, slab_of); });
  return out;
}

}  // namespace csph
