#pragma once
// Helpers shared by the unit tests that parse deck text (test_deck, test_solids, test_detonators).
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "csph/core/require.hpp"
#include "csph/io/deck.hpp"

namespace csph::decktest {

// `text` with the first occurrence of `from` replaced by `to` (a test failure if it is absent).
inline std::string with(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The InputError message parse_deck gives for `text` (source name "test.toml"), or "" if none.
inline std::string deck_error(std::string_view text, const std::vector<std::string>& sets = {}) {
  try {
    parse_deck(text, "test.toml", sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace csph::decktest
