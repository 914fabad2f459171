#include "csph/core/require.hpp"

#include <fmt/format.h>

namespace csph {

void require_failed(const char* expr, const char* file, int line, const std::string& msg) {
  throw std::logic_error(fmt::format("{} ({}:{}: requirement '{}' failed)", msg, file, line, expr));
}

}  // namespace csph
