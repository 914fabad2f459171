#pragma once
// REFERENCES: shell-paper Sec. III A, Eqs. 1-4, Table I; physics-notes.md sections 3 and 7;
// docs/strength.md (J1-J10, R3); docs/equations.md (E64-E66).
// The boron-carbide strength model in runs ("johnson_holmquist" in the strength registry).
#include <memory>
#include <string>
#include <vector>

#include "csph/materials/strength.hpp"

namespace csph::strength {

// Deck parameters of the model (the EOS keys K1..K3, T_i, T_f come from eos "b4c_polynomial").
const std::vector<ParamSpec>& johnson_holmquist_param_specs();
std::unique_ptr<StrengthModel> make_johnson_holmquist(const ParamSet& p);
// Cross-parameter checks (validate(JhParams)): "" or "... parameter 'NAME' = VALUE why".
std::string check_johnson_holmquist(const ParamSet& p);

}  // namespace csph::strength
