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

}  // namespace csph
