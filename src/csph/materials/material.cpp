#include "csph/materials/material.hpp"

#include <fmt/format.h>

#include "csph/core/require.hpp"
#include "csph/materials/library.hpp"

namespace csph {

Material::Material(MaterialDef def) : def_(std::move(def)) {
  const EosEntry* e = find_eos(def_.eos);
  CSPH_REQUIRE(e != nullptr, "unknown EOS " + def_.eos);
  eos_ = e->make(def_.params);
  if (!def_.strength.empty()) {
    const StrengthEntry* st = find_strength(def_.strength);
    CSPH_REQUIRE(st != nullptr, "unknown strength model " + def_.strength);
    strength_ = st->make(def_.params);
  }
  p_cav_ = def_.params.get_or("cavitation_pressure", 0.0);
}

std::vector<int> Material::required_fields() const {
  std::vector<int> f = eos_->required_fields();
  if (eos_->has_temperature()) f.push_back(F::temperature.index);
  if (p_cav_ > 0) f.push_back(F::tensile_failed.index);
  if (strength_) {
    for (int k : {F::deviatoric_stress.index, F::deviatoric_stress_rate.index, F::stress_half.index,
                  F::equivalent_stress.index, F::plastic_strain.index, F::spin.index})
      f.push_back(k);
    for (int k : strength_->extra_fields()) f.push_back(k);
  }
  return f;
}

void Material::update(ParticleStore& ps, std::size_t b, std::size_t e) const {
  eos_->update(ps, b, e);
  if (strength_) strength_->update_state(ps, b, e);
  if (p_cav_ > 0) apply_tensile_failure_range(p_cav_, ps, b, e);
}

const std::vector<ParamSpec>& common_param_specs() {
  static const std::vector<ParamSpec> specs = {
      {"cavitation_pressure", "GPa",
       "tensile failure: fails once p < -cavitation_pressure, then carries no tension "
       "(0: off; lead 1 GPa, shell-paper Sec. IV D)",
       0.0, 0.0, 1e4, false}};
  return specs;
}

std::vector<ParamSpec> material_param_specs(const std::string& eos, const std::string& strength) {
  std::vector<ParamSpec> specs;
  if (const EosEntry* e = find_eos(eos)) specs = e->params;
  if (const StrengthEntry* s = strength.empty() ? nullptr : find_strength(strength))
    specs.insert(specs.end(), s->params.begin(), s->params.end());
  for (const auto& s : common_param_specs()) specs.push_back(s);
  return specs;
}

MaterialDef resolve_material(const std::string& name, const std::string& library,
                             const std::string& eos,
                             const std::vector<std::pair<std::string, double>>& overrides,
                             const std::string& context, const std::string& strength) {
  MaterialDef d;
  d.name = name;
  d.library = library;
  if (!library.empty()) {
    const LibrarySet* set = find_library_set(library);
    if (!set) throw InputError(fmt::format("{}: unknown library set '{}'", context, library));
    d.eos = set->eos;
    d.source = set->source;
    for (const auto& [k, v] : set->params) d.params.set(k, v);
  }
  if (!eos.empty()) d.eos = eos;
  if (d.eos.empty())
    throw InputError(fmt::format("{}: give 'library' or 'eos' for material '{}'", context, name));
  const EosEntry* e = find_eos(d.eos);
  if (!e) throw InputError(fmt::format("{}: unknown eos '{}'", context, d.eos));
  const StrengthEntry* st = nullptr;
  if (!strength.empty()) {
    st = find_strength(strength);
    if (!st) throw InputError(fmt::format("{}: unknown strength model '{}'", context, strength));
    d.strength = strength;
    if (const LibraryStrength* ls = find_library_strength(library, strength)) {
      for (const auto& [k, v] : ls->params) d.params.set(k, v);
      d.source += "; strength: " + ls->source;
    }
  }
  const auto specs = material_param_specs(d.eos, d.strength);
  for (const auto& [k, v] : overrides) {
    bool known = false;
    for (const auto& s : specs) known = known || s.name == k;
    if (!known)
      throw InputError(fmt::format("{}: '{}' is not a parameter of eos '{}'{}", context, k, d.eos,
                                   d.strength.empty()
                                       ? std::string(" (no strength model: set strength = \"...\")")
                                       : fmt::format(" or strength '{}'", d.strength)));
    d.params.set(k, v);
  }
  if (d.source.empty()) d.source = "deck";
  resolve_params(specs, d.params, context);
  if (e->validate)
    if (const std::string why = e->validate(d.params); !why.empty())
      throw InputError(fmt::format("{}: {}", context, why));
  if (st && st->check) {
    const std::string why = st->check(d.params);
    if (!why.empty()) throw InputError(fmt::format("{}: {}", context, why));
  }
  return d;
}

}  // namespace csph
