#pragma once
// Helpers shared by the benchmarks: the process CPU time and a hash of the owned state.
#include <sys/resource.h>

#include <cstddef>
#include <cstdint>
#include <span>

#include "csph/particles/store.hpp"

namespace bench {

// User + system time of the process (all threads), seconds.
inline double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// FNV-1a over the bits of the owned state (position, velocity, density, energy and, where the
// store has it, the deviatoric stress), in store order: equal hashes mean an optimisation left
// the trajectory bitwise unchanged (for the same thread count).
inline std::uint64_t state_hash(const csph::ParticleStore& ps) {
  std::uint64_t hsh = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < bytes; ++k) hsh = (hsh ^ c[k]) * 1099511628211ull;
  };
  const auto x = ps[csph::F::position];
  const auto v = ps[csph::F::velocity];
  const auto rho = ps[csph::F::density];
  const auto e = ps[csph::F::specific_energy];
  std::span<const csph::SymTensor3> S;
  if (ps.enabled(csph::F::deviatoric_stress)) S = ps[csph::F::deviatoric_stress];
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    mix(&x[i], sizeof(x[i]));
    mix(&v[i], sizeof(v[i]));
    mix(&rho[i], sizeof(rho[i]));
    mix(&e[i], sizeof(e[i]));
    if (!S.empty()) mix(&S[i], sizeof(S[i]));
  }
  return hsh;
}

}  // namespace bench
