#pragma once
// The strict TOML deck parser (design.md section 5; every key is documented in docs/deck.md).
//
// Strict means: an unknown key, a wrong type or a value out of its physical range is an
// InputError whose what() reads "FILE:LINE:COL: key.path: message" (with "(did you mean 'x'?)"
// where an allowed name is within edit distance 2). A value that came from --set (or a table that
// --set created) is located as "FILE: --set key.path=VALUE" instead of by line. Nothing is run on
// error.
#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

#include "csph/io/config.hpp"

namespace csph {

// Parse and validate a deck file; `sets` are --set arguments "key.path=value", applied in order
// before validation. SimulationConfig::resolved_toml holds the resolved deck (defaults filled in,
// material parameters fully resolved) which parse_deck accepts again and which gives the same
// configuration.
SimulationConfig load_deck(const std::string& path, const std::vector<std::string>& sets = {});

// As load_deck, on text already in memory; `source_name` is used in messages and in deck_path.
SimulationConfig parse_deck(std::string_view text, const std::string& source_name,
                            const std::vector<std::string>& sets = {});

// Apply one "--set a.b.c=VALUE" to a TOML table. VALUE is parsed as a TOML value (1.5, "str",
// [1, 2], true, { x = 1 }); if that fails it is taken as a bare string. Arrays (of tables) are
// addressed by 0-based index: bodies.0.spacing; an index equal to the array's size appends.
// Missing tables are created (a missing key followed by an index creates an array). The new
// node's source path, and that of every table or array it creates, is the whole argument
// "--set a.b.c=VALUE", so that errors name it. Throws InputError on malformed input.
void apply_set(toml::table& root, const std::string& assignment);

// Throws InputError naming the key unless a --set argument may apply to a restart: run.*,
// output.* and meta.* keys; the other sections (materials, bodies, boundaries, energy_sources,
// probes, detonators, model, packing) made the state the checkpoint holds.
void check_restart_set(const std::string& assignment);

}  // namespace csph
