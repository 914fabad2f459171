#include "csph/materials/params.hpp"

#include <fmt/format.h>

#include "csph/core/require.hpp"

namespace csph {

double ParamSet::get(const std::string& k) const {
  auto it = values_.find(k);
  if (it == values_.end()) throw InputError(fmt::format("missing material parameter '{}'", k));
  return it->second;
}

double ParamSet::get_or(const std::string& k, double fallback) const {
  auto it = values_.find(k);
  return it == values_.end() ? fallback : it->second;
}

std::string check_param(const ParamSpec& s, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  if (s.min_exclusive ? !(v > s.min) : !(v >= s.min))
    return fmt::format("must be {} {}", s.min_exclusive ? ">" : ">=", s.min);
  if (!(v <= s.max)) return fmt::format("must be <= {}", s.max);
  return {};
}

void resolve_params(const std::vector<ParamSpec>& specs, ParamSet& ps, const std::string& context) {
  for (const auto& s : specs) {
    if (!ps.has(s.name)) {
      if (!s.default_value)
        throw InputError(fmt::format("{}: required parameter '{}' ({}, {}) is missing", context,
                                     s.name, s.unit, s.description));
      ps.set(s.name, *s.default_value);
    }
    const std::string why = check_param(s, ps.get(s.name));
    if (!why.empty())
      throw InputError(fmt::format("{}: parameter '{}' = {} {} ({})", context, s.name,
                                   ps.get(s.name), why, s.description));
  }
}

}  // namespace csph
