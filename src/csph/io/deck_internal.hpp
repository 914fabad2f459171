#pragma once
// Internals of the deck parser shared by deck*.cpp: located errors, did-you-mean, and a checked
// reader over one TOML table. Not part of the io layer's public interface.
#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csph/core/vec3.hpp"
#include "csph/io/config.hpp"

namespace csph::deck {

// "FILE:LINE:COL", "FILE: --set key.path=VALUE" (a node that came from --set) or "FILE" (no
// source).
std::string location(const std::string& file, const toml::source_region& r);

// Throws InputError "LOC: key: msg".
[[noreturn]] void fail(const std::string& file, const toml::source_region& r,
                       const std::string& key, const std::string& msg);

// Optimal-string-alignment edit distance.
int edit_distance(std::string_view a, std::string_view b);
// " (did you mean 'x'?)" for the closest candidate within distance 2, else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

// "string", "integer", "float", "array", "table", ...
std::string type_name(const toml::node& n);

// TOML text helpers for the resolved deck.
std::string toml_quote(std::string_view s);  // a basic string literal with escapes
std::string toml_number(double v);           // shortest round-trip, always a TOML float
std::string toml_vec3(const Vec3& v);

// True for a non-empty TOML bare key ([A-Za-z0-9_-]+).
bool is_bare_key(std::string_view s);

// An interval of allowed numbers; describe() gives "> 0", ">= 0", "in (0, 1]".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;
};
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr Range kAny{};
inline constexpr Range kPositive{0.0, kInf, true, false};
inline constexpr Range kNonNegative{0.0, kInf, false, false};

// A checked view of one table: the constructor rejects keys not in `allowed` (the earliest in
// the file first, with did-you-mean; `unknown_what` is the message); the readers reject wrong types
// and out-of-range values, naming path.key.
class Table {
 public:
  Table(const std::string& file, const toml::table& t, std::string path,
        const std::vector<std::string>& allowed, const std::string& unknown_what = "unknown key");

  const std::string& file() const { return file_; }
  const toml::table& raw() const { return *t_; }
  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const;
  const toml::node* get(std::string_view key) const { return t_->get(key); }
  bool has(std::string_view key) const { return t_->contains(key); }

  [[noreturn]] void fail_at(std::string_view key, const std::string& msg) const;  // at the value
  [[noreturn]] void fail_here(const std::string& msg) const;                      // at the table
  [[noreturn]] void fail_missing(std::string_view key, const std::string& what) const;

  double number(std::string_view key, Range r) const;  // required
  double number(std::string_view key, double def, Range r) const;
  std::optional<double> maybe_number(std::string_view key, Range r) const;
  long integer(std::string_view key, long def, long lo, long hi) const;
  bool boolean(std::string_view key, bool def) const;
  std::string string(std::string_view key, const std::string& def) const;
  std::optional<std::string> maybe_string(std::string_view key) const;
  // A string from `options` (did-you-mean otherwise); required when def is empty.
  std::string choice(std::string_view key, std::optional<std::string> def,
                     const std::vector<std::string>& options) const;
  Vec3 vec3(std::string_view key) const;  // required
  Vec3 vec3(std::string_view key, const Vec3& def) const;
  std::vector<double> numbers(std::string_view key, Range r) const;  // default: empty
  std::optional<std::vector<std::string>> strings(std::string_view key) const;
  // A sub-table (required): its reader, path path.key.
  Table table(std::string_view key, const std::vector<std::string>& allowed) const;
  // An optional array of tables; each element's path is path.key.N.
  std::vector<const toml::table*> tables(std::string_view key) const;

 private:
  double checked_number(const toml::node& n, const std::string& key, Range r) const;

  std::string file_;
  const toml::table* t_;
  std::string path_;
};

// The deck's sections (deck.cpp, deck_sections.cpp), read from the top-level table.
void read_materials(const Table& root, SimulationConfig& c);
void read_bodies(const Table& root, SimulationConfig& c);
void read_boundaries(const Table& root, SimulationConfig& c);
void read_packing(const Table& root, SimulationConfig& c);
void read_energy_sources(const Table& root, SimulationConfig& c);
void read_probes(const Table& root, SimulationConfig& c);
void read_detonators(const Table& root, SimulationConfig& c);  // deck_explosive.cpp
void emit_detonators(const SimulationConfig& c, std::string& out);

// Fill the resolved TOML text of a validated configuration.
std::string emit_resolved(const SimulationConfig& cfg);

}  // namespace csph::deck
