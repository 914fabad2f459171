#pragma once
// REFERENCES: design.md section 6 (ParaView opens DIR/snapshots.xdmf as a time series).
//
// An XDMF 3 file, read by ParaView 5.11's "XDMF Reader" (Xdmf3), describing the snapshots as a
// Temporal collection of Uniform grids: a Polyvertex topology of N points, XYZ geometry from
// /particles/position, and one Node-centred attribute per output field (Scalar, Vector or Tensor6;
// Tensor6 components in the file order xx yy zz xy yz zx, which is also ParaView's order for
// symmetric tensors). The HDF references are relative to the .xdmf file, so a run directory can
// be moved or copied as a whole.
#include <cstddef>
#include <string>
#include <vector>

#include "csph/particles/store.hpp"

namespace csph {

class XdmfSeries {
 public:
  explicit XdmfSeries(std::string xdmf_path);  // e.g. DIR/snapshots.xdmf

  // Appends the grid of a snapshot just written by write_snapshot: `h5_relative_path` relative
  // to the .xdmf (e.g. "snapshots/snap_000003.h5"), `n` particles, fields as written from `ps`
  // (enabled and output = true).
  void add(const std::string& h5_relative_path, double time, std::size_t n,
           const ParticleStore& ps);

  // Rewrites the whole file atomically (temp + rename). Throws RuntimeFailure.
  void write() const;

  // For restarts: replaces the entries by those of the existing file with time <= up_to_time, so
  // that later add() calls append to them. A missing file gives an empty series; a file that is
  // not such a series throws InputError.
  void load_existing(double up_to_time);

  const std::string& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }
  double time(std::size_t i) const { return entries_[i].time; }

 private:
  struct Entry {
    double time;
    std::string xml;  // the rendered <Grid GridType="Uniform"> element
  };
  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace csph
