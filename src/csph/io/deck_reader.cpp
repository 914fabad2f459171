// Deck parser internals: located errors, did-you-mean, TOML text helpers and the checked table
// reader (deck_internal.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "csph/core/require.hpp"
#include "csph/io/deck_internal.hpp"

namespace csph::deck {

std::string location(const std::string& file, const toml::source_region& r) {
  if (r.path && *r.path != file && r.path->starts_with("--set ")) return file + ": " + *r.path;
  if (r.begin.line == 0) return file;
  return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

void fail(const std::string& file, const toml::source_region& r, const std::string& key,
          const std::string& msg) {
  throw InputError(fmt::format("{}: {}: {}", location(file, r), key, msg));
}

int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return {};  // not worth the quadratic cost
  const std::string* best = nullptr;
  int best_d = 3;
  for (const auto& c : candidates) {
    const int d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = &c;
  }
  return best ? fmt::format(" (did you mean '{}'?)", *best) : std::string{};
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    default:
      return "none";
  }
}

std::string toml_quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f)
          out += fmt::format("\\u{:04X}", c);
        else
          out += ch;
    }
  }
  return out + "\"";
}

std::string toml_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string toml_vec3(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", toml_number(v.x), toml_number(v.y), toml_number(v.z));
}

bool is_bare_key(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

bool Range::contains(double v) const {
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return "finite";
}

// ---------------------------------------------------------------------------------------------

Table::Table(const std::string& file, const toml::table& t, std::string path,
             const std::vector<std::string>& allowed, const std::string& unknown_what)
    : file_(file), t_(&t), path_(std::move(path)) {
  const toml::source_region* first = nullptr;
  const toml::key* first_key = nullptr;
  auto rank = [](const toml::source_region& r) {
    return r.begin.line == 0 ? UINT64_MAX
                             : (static_cast<std::uint64_t>(r.begin.line) << 32) | r.begin.column;
  };
  for (auto&& [k, v] : t) {
    if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
    const toml::source_region& r = k.source().begin.line != 0 ? k.source() : v.source();
    if (!first || rank(r) < rank(*first)) first = &r, first_key = &k;
  }
  if (first)
    fail(file_, *first, key_path(first_key->str()),
         unknown_what + did_you_mean(first_key->str(), allowed));
}

std::string Table::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Table::fail_at(std::string_view key, const std::string& msg) const {
  const toml::node* n = get(key);
  fail(file_, n ? n->source() : t_->source(), key_path(key), msg);
}

void Table::fail_here(const std::string& msg) const {
  fail(file_, t_->source(), path_, msg);
}

void Table::fail_missing(std::string_view key, const std::string& what) const {
  fail(file_, t_->source(), key_path(key), "required " + what + " is missing");
}

double Table::checked_number(const toml::node& n, const std::string& key, Range r) const {
  double v = 0;
  if (const auto* f = n.as_floating_point())
    v = f->get();
  else if (const auto* i = n.as_integer())
    v = static_cast<double>(i->get());
  else
    fail(file_, n.source(), key, "expected a number, got " + type_name(n));
  if (!std::isfinite(v)) fail(file_, n.source(), key, fmt::format("must be finite, got {}", v));
  if (!r.contains(v))
    fail(file_, n.source(), key, fmt::format("must be {}, got {}", r.describe(), v));
  return v;
}

double Table::number(std::string_view key, Range r) const {
  if (auto v = maybe_number(key, r)) return *v;
  fail_missing(key, "number");
}

double Table::number(std::string_view key, double def, Range r) const {
  return maybe_number(key, r).value_or(def);
}

std::optional<double> Table::maybe_number(std::string_view key, Range r) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  return checked_number(*n, key_path(key), r);
}

long Table::integer(std::string_view key, long def, long lo, long hi) const {
  const toml::node* n = get(key);
  if (!n) return def;
  const auto* i = n->as_integer();
  if (!i) fail_at(key, "expected an integer, got " + type_name(*n));
  const std::int64_t v = i->get();
  if (v < lo || v > hi)
    fail_at(key, hi == LONG_MAX ? fmt::format("must be >= {}, got {}", lo, v)
                                : fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return static_cast<long>(v);
}

bool Table::boolean(std::string_view key, bool def) const {
  const toml::node* n = get(key);
  if (!n) return def;
  const auto* b = n->as_boolean();
  if (!b) fail_at(key, "expected a boolean, got " + type_name(*n));
  return b->get();
}

std::optional<std::string> Table::maybe_string(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* s = n->as_string();
  if (!s) fail_at(key, "expected a string, got " + type_name(*n));
  return s->get();
}

std::string Table::string(std::string_view key, const std::string& def) const {
  return maybe_string(key).value_or(def);
}

std::string Table::choice(std::string_view key, std::optional<std::string> def,
                          const std::vector<std::string>& options) const {
  auto v = maybe_string(key);
  if (!v) {
    if (!def) fail_missing(key, "string");
    return *def;
  }
  if (std::find(options.begin(), options.end(), *v) != options.end()) return *v;
  std::string list;
  for (const auto& o : options) list += (list.empty() ? "'" : ", '") + o + "'";
  fail_at(key, fmt::format("'{}' is not one of {}{}", *v, list, did_you_mean(*v, options)));
}

Vec3 Table::vec3(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail_missing(key, "3-vector");
  const auto* a = n->as_array();
  if (!a) fail_at(key, "expected an array of 3 numbers, got " + type_name(*n));
  if (a->size() != 3)
    fail_at(key, fmt::format("expected an array of 3 numbers, got {} elements", a->size()));
  Vec3 v;
  for (int k = 0; k < 3; ++k)
    v[k] = checked_number(*a->get(static_cast<std::size_t>(k)), key_path(key), kAny);
  return v;
}

Vec3 Table::vec3(std::string_view key, const Vec3& def) const {
  return has(key) ? vec3(key) : def;
}

std::vector<double> Table::numbers(std::string_view key, Range r) const {
  std::vector<double> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a) fail_at(key, "expected an array of numbers, got " + type_name(*n));
  for (const auto& e : *a) out.push_back(checked_number(e, key_path(key), r));
  return out;
}

std::optional<std::vector<std::string>> Table::strings(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* a = n->as_array();
  if (!a) fail_at(key, "expected an array of strings, got " + type_name(*n));
  std::vector<std::string> out;
  for (const auto& e : *a) {
    const auto* s = e.as_string();
    if (!s) fail(file_, e.source(), key_path(key), "expected a string, got " + type_name(e));
    out.push_back(s->get());
  }
  return out;
}

Table Table::table(std::string_view key, const std::vector<std::string>& allowed) const {
  const toml::node* n = get(key);
  if (!n) fail_missing(key, "table");
  const auto* t = n->as_table();
  if (!t) fail_at(key, "expected a table, got " + type_name(*n));
  return Table(file_, *t, key_path(key), allowed);
}

std::vector<const toml::table*> Table::tables(std::string_view key) const {
  std::vector<const toml::table*> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a)
    fail_at(key, fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*n)));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.as_table())
      fail(file_, e.source(), fmt::format("{}.{}", key_path(key), i),
           "expected a table, got " + type_name(e));
    out.push_back(e.as_table());
  }
  return out;
}

}  // namespace csph::deck
