// --set key.path=VALUE overrides (deck.hpp apply_set).
#include <fmt/format.h>

#include <charconv>

#include "csph/core/require.hpp"
#include "csph/io/deck.hpp"
#include "csph/io/deck_internal.hpp"

namespace csph {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

bool is_index(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
}

// The value of `v = TEXT` parsed with source path `src`, or null if TEXT is not one TOML value.
std::optional<toml::table> parse_value(const std::string& text, const std::string& src) {
  try {
    toml::table doc = toml::parse("v = " + text, src);
    if (doc.size() == 1 && doc.contains("v")) return doc;
  } catch (const toml::parse_error&) {
  }
  return std::nullopt;
}

}  // namespace

void check_restart_set(const std::string& assignment) {
  const std::string key = trim(std::string_view(assignment).substr(0, assignment.find('=')));
  const std::string top = key.substr(0, key.find('.'));
  if (top == "run" || top == "output" || top == "meta") return;
  throw InputError(fmt::format(
      "--set {}: '{}' cannot change on restart: the particles, materials and state come from the "
      "checkpoint, made by the stored deck's [{}]; a restart takes run.*, output.* and meta.* keys "
      "only",
      assignment, key, top));
}

void apply_set(toml::table& root, const std::string& assignment) {
  auto bad = [&](const std::string& msg) -> InputError {
    return InputError(fmt::format("--set {}: {}", assignment, msg));
  };
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw bad("expected key.path=value");
  const std::string key = trim(std::string_view(assignment).substr(0, eq));
  const std::string text = trim(std::string_view(assignment).substr(eq + 1));
  if (key.empty()) throw bad("empty key path");
  if (text.empty()) throw bad("empty value (use \"\" for an empty string)");

  std::vector<std::string> segs;
  for (std::size_t b = 0;;) {
    const auto d = key.find('.', b);
    segs.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
    if (!deck::is_bare_key(segs.back()))
      throw bad(
          fmt::format("bad key segment '{}' (keys are [A-Za-z0-9_-], joined by '.')", segs.back()));
    if (d == std::string::npos) break;
    b = d + 1;
  }

  // The parser's limits (deck.cpp check_limits): toml++ recurses per segment and per bracket.
  if (segs.size() > 32) throw bad(fmt::format("a key of {} segments; at most 32", segs.size()));
  int depth = 0;
  char quote = 0;
  for (char ch : text) {
    if (quote)
      quote = ch == quote ? 0 : quote;
    else if (ch == '"' || ch == '\'')
      quote = ch;
    else if ((ch == '[' || ch == '{') && ++depth > 32)
      throw bad("a value with arrays or tables nested deeper than 32");
    else if ((ch == ']' || ch == '}') && depth > 0)
      --depth;
  }

  // Values and the tables and arrays the path creates are located by the whole argument.
  const std::string src = "--set " + key + "=" + text;
  std::optional<toml::table> doc = parse_value(text, src);
  if (!doc) doc = parse_value(deck::toml_quote(text), src);  // a bare string
  if (!doc) throw bad("value is not valid UTF-8 text");
  toml::node& value = *doc->get("v");
  auto fresh_table = [&] { return std::move(*parse_value("{}", src)->get_as<toml::table>("v")); };
  auto fresh_array = [&] { return std::move(*parse_value("[]", src)->get_as<toml::array>("v")); };

  toml::node* cur = &root;
  std::string walked;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string& seg = segs[i];
    const bool last = i + 1 == segs.size();
    const bool next_is_index = !last && is_index(segs[i + 1]);
    const std::string parent = walked;
    walked += (walked.empty() ? "" : ".") + seg;
    if (toml::table* t = cur->as_table()) {
      if (last) {
        t->insert_or_assign(seg, std::move(value));
        return;
      }
      toml::node* child = t->get(seg);
      if (!child) {
        if (next_is_index)
          t->insert_or_assign(seg, fresh_array());
        else
          t->insert_or_assign(seg, fresh_table());
        child = t->get(seg);
      }
      cur = child;
    } else if (toml::array* a = cur->as_array()) {
      if (!is_index(seg)) throw bad(fmt::format("'{}' is an array: expected an index", walked));
      std::size_t idx = 0;
      const auto r = std::from_chars(seg.data(), seg.data() + seg.size(), idx);
      if (r.ec != std::errc{} || idx > a->size())
        throw bad(
            fmt::format("index {} out of range ({} elements; the size appends)", seg, a->size()));
      if (last) {
        if (idx == a->size())
          a->push_back(std::move(value));
        else
          a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(idx), std::move(value));
        return;
      }
      if (idx == a->size()) {
        if (next_is_index)
          a->push_back(fresh_array());
        else
          a->push_back(fresh_table());
      }
      cur = a->get(idx);
    } else {
      throw bad(fmt::format("'{}' is a {}, not a table or array", parent, deck::type_name(*cur)));
    }
  }
}

}  // namespace csph
