#include "csph/io/checkpoint.hpp"

#include "csph/io/hdf5_file.hpp"

namespace csph {

void write_checkpoint(const std::string& path, const ParticleStore& ps, const SnapshotMeta& meta,
                      const CheckpointState& st) {
  h5::write_atomically(path, [&](h5::File& f) {
    io_detail::write_particle_file(f, ps, meta, io_detail::FileKind::checkpoint);
    const h5::Id state = f.create_group(f.root(), "state");
    const h5::Id scalars = f.create_group(state, "scalars");
    for (const auto& [k, v] : st.scalars) f.write_attr(scalars, k, v);
    const h5::Id integers = f.create_group(state, "integers");
    for (const auto& [k, v] : st.integers) f.write_attr(integers, k, v);
    const h5::Id strings = f.create_group(state, "strings");
    for (const auto& [k, v] : st.strings) f.write_attr(strings, k, v);
  });
}

LoadedCheckpoint read_checkpoint(const std::string& path, ParticleStore& ps) {
  const h5::File f = h5::File::open_read(path);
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
  out.meta = io_detail::read_particle_file(f, ps, true, &out.defaulted);
  return out;
}

}  // namespace csph
