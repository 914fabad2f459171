#include "csph/setup/fill.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "csph/core/require.hpp"
#include "csph/kernels/kernels.hpp"

namespace csph {

bool inside(const ShapeSpec& s, const Vec3& x) {
  switch (s.kind) {
    case ShapeSpec::Kind::box:
      return x.x >= s.lo.x && x.x < s.hi.x && x.y >= s.lo.y && x.y < s.hi.y && x.z >= s.lo.z &&
             x.z < s.hi.z;
    case ShapeSpec::Kind::sphere:
      return norm2(x - s.center) < s.radius * s.radius;
    case ShapeSpec::Kind::spherical_shell: {
      const double r2 = norm2(x - s.center);
      return r2 >= s.inner * s.inner && r2 < s.outer * s.outer;
    }
    case ShapeSpec::Kind::cylinder: {
      const Vec3 d = x - s.center;
      const double a = dot(d, s.axis);
      return std::abs(a) <= 0.5 * s.length && norm2(d - a * s.axis) < s.radius * s.radius;
    }
  }
  return false;
}

namespace {
void bounds(const ShapeSpec& s, Vec3& lo, Vec3& hi) {
  switch (s.kind) {
    case ShapeSpec::Kind::box:
      lo = s.lo, hi = s.hi;
      return;
    case ShapeSpec::Kind::sphere: {
      const Vec3 r{s.radius, s.radius, s.radius};
      lo = s.center - r, hi = s.center + r;
      return;
    }
    case ShapeSpec::Kind::spherical_shell: {
      const Vec3 r{s.outer, s.outer, s.outer};
      lo = s.center - r, hi = s.center + r;
      return;
    }
    case ShapeSpec::Kind::cylinder: {
      const double e = s.radius + 0.5 * s.length;
      const Vec3 r{e, e, e};
      lo = s.center - r, hi = s.center + r;
      return;
    }
  }
}
}  // namespace

std::vector<Vec3> lattice_points(const BodySpec& b) {
  Vec3 lo, hi;
  bounds(b.shape, lo, hi);
  return lattice_points(b, lo, hi);
}

std::vector<Vec3> lattice_points(const BodySpec& b, const Vec3& lo_in, const Vec3& hi_in) {
  Vec3 lo, hi;
  bounds(b.shape, lo, hi);
  for (int k = 0; k < 3; ++k) lo[k] = std::max(lo[k], lo_in[k]), hi[k] = std::min(hi[k], hi_in[k]);
  if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return {};
  const double dx = b.spacing;
  std::vector<Vec3> pts;
  // Anchor: boxes at their lower corner (adjacent boxes and periodic images tile exactly),
  // round shapes at their centre.
  Vec3 box_lo, box_hi;
  bounds(b.shape, box_lo, box_hi);
  const Vec3 anchor = b.shape.kind == ShapeSpec::Kind::box ? box_lo : b.shape.center;
  std::vector<Vec3> basis;
  double a = dx;
  if (b.lattice == "fcc") {
    a = std::cbrt(4.0) * dx;  // 4 points per cubic cell of edge a: a^3/4 = dx^3
    basis = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  } else {
    basis = {{0, 0, 0}};
  }
  auto first = [&](double l, double anc) { return std::floor((l - anc) / a) - 1; };
  const double i0 = first(lo.x, anchor.x), j0 = first(lo.y, anchor.y), k0 = first(lo.z, anchor.z);
  const long ni = static_cast<long>(std::ceil((hi.x - lo.x) / a)) + 3;
  const long nj = static_cast<long>(std::ceil((hi.y - lo.y) / a)) + 3;
  const long nk = static_cast<long>(std::ceil((hi.z - lo.z) / a)) + 3;
  for (long i = 0; i < ni; ++i)
    for (long j = 0; j < nj; ++j)
      for (long k = 0; k < nk; ++k)
        for (const Vec3& o : basis) {
          const Vec3 q{anchor.x + (i0 + i + 0.25 + o.x) * a, anchor.y + (j0 + j + 0.25 + o.y) * a,
                       anchor.z + (k0 + k + 0.25 + o.z) * a};
          const Vec3 qq =
              b.lattice == "fcc" ? q : Vec3{q.x + 0.25 * a, q.y + 0.25 * a, q.z + 0.25 * a};
          if (inside(b.shape, qq)) pts.push_back(qq);
        }
  return pts;
}

std::vector<std::size_t> fill_bodies(std::span<const BodySpec> bodies,
                                     std::span<const std::vector<Vec3>> points,
                                     std::span<const double> particle_volume,
                                     std::span<const int> body_material,
                                     std::span<const std::unique_ptr<Material>> materials,
                                     double h_factor, ParticleStore& ps) {
  std::vector<std::size_t> counts;
  for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
    const BodySpec& b = bodies[bi];
    const int mid = body_material[bi];
    const Material& mat = *materials[static_cast<std::size_t>(mid)];
    const auto& pts = points[bi];
    const std::size_t n0 = ps.n_owned();
    ps.resize_owned(n0 + pts.size());
    const double rho = b.density.value_or(mat.rho0());
    const double e = b.pressure ? mat.eos().energy_from_pressure(rho, *b.pressure)
                                : b.specific_energy.value_or(0.0);
    const double vol = particle_volume[bi];
    auto id = ps[F::id];
    auto mt = ps[F::material];
    auto x = ps[F::position];
    auto v = ps[F::velocity];
    auto m = ps[F::mass];
    auto r = ps[F::density];
    auto u = ps[F::specific_energy];
    auto h = ps[F::smoothing_length];
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::size_t i = n0 + k;
      id[i] = static_cast<std::int64_t>(i);
      mt[i] = mid;
      x[i] = pts[k];
      Vec3 vel = b.velocity;
      if (b.radial_velocity != 0) {
        const Vec3 d = pts[k] - b.radial_center;
        const double dn = norm(d);
        if (dn > 0) vel += (b.radial_velocity / dn) * d;
      }
      v[i] = vel;
      m[i] = rho * vol;
      r[i] = rho;
      u[i] = e;
      h[i] = h_factor * b.spacing;
    }
    counts.push_back(pts.size());
  }
  return counts;
}

void deposit_energy(const EnergySourceSpec& src, ParticleStore& ps) {
  const auto x = ps[F::position];
  const auto m = ps[F::mass];
  auto u = ps[F::specific_energy];
  const double hk = src.radius / kernels::kSupport;
  double wsum = 0;
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    wsum += kernels::WendlandC2::w(norm(x[i] - src.position), hk);
  if (!(wsum > 0))
    throw InputError(fmt::format("{}{}energy source at [{}, {}, {}] radius {}: no particle inside",
                                 src.where, src.where.empty() ? "" : ": ", src.position.x,
                                 src.position.y, src.position.z, src.radius));
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const double w = kernels::WendlandC2::w(norm(x[i] - src.position), hk);
    if (w > 0) u[i] += src.energy * (w / wsum) / m[i];
  }
}

}  // namespace csph
