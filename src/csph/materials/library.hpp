#pragma once
// The material library: named parameter sets, each with its source (design.md section 2).
#include <string>
#include <utility>
#include <vector>

namespace csph {

struct LibrarySet {
  std::string name;
  std::string description;
  std::string eos;
  std::vector<std::pair<std::string, double>> params;
  std::string source;  // citation and trust label (physics-notes.md section 1)
};

const std::vector<LibrarySet>& material_library();
const LibrarySet* find_library_set(const std::string& name);

// Strength parameters of a library set for one strength model: used as the starting values when
// a deck selects that model (materials.NAME.strength) for a material from this set.
struct LibraryStrength {
  std::string set;    // library set name
  std::string model;  // strength registry name
  std::vector<std::pair<std::string, double>> params;
  std::string source;
};

const std::vector<LibraryStrength>& strength_library();
const LibraryStrength* find_library_strength(const std::string& set, const std::string& model);

}  // namespace csph
