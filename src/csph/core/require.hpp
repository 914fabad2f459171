#pragma once
// CSPH_REQUIRE: a checked precondition that is always on and throws csph::Error with a message.
// CSPH_ASSERT: an internal invariant, on in debug builds only.
#include <cassert>
#include <stdexcept>
#include <string>

namespace csph {

// Bad user input (deck, command line, files): exit status 1, nothing run.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure while running (non-finite state, solver failure): exit status 2.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void require_failed(const char* expr, const char* file, int line,
                                 const std::string& msg);

}  // namespace csph

#define CSPH_REQUIRE(cond, msg)                                            \
  do {                                                                     \
    if (!(cond)) ::csph::require_failed(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)

#ifdef NDEBUG
#define CSPH_ASSERT(cond) ((void)0)
#else
#define CSPH_ASSERT(cond) assert(cond)
#endif
