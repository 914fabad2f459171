#pragma once
// Model parameters: each model declares its parameters (name, unit, allowed range, default,
// meaning); a deck's material table supplies values that are checked against these specs. The
// same specs drive `csph materials` and docs/deck.md.
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace csph {

struct ParamSpec {
  std::string name;
  std::string unit;
  std::string description;
  std::optional<double> default_value;  // empty: required
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  // value must be > min rather than >= min
};

// A resolved set of numeric parameters for one material (all models of it).
class ParamSet {
 public:
  void set(const std::string& k, double v) { values_[k] = v; }
  bool has(const std::string& k) const { return values_.count(k) != 0; }
  // Value of a parameter; throws InputError naming the key if it is missing.
  double get(const std::string& k) const;
  double get_or(const std::string& k, double fallback) const;
  const std::map<std::string, double>& values() const { return values_; }

 private:
  std::map<std::string, double> values_;
};

// Checks one value against its spec; returns an empty string if allowed, else the reason
// ("must be > 0", ...).
std::string check_param(const ParamSpec& spec, double value);

// Fills defaults and checks every spec'd value; throws InputError naming `context` and the key.
void resolve_params(const std::vector<ParamSpec>& specs, ParamSet& ps, const std::string& context);

}  // namespace csph
