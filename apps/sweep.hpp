#pragma once
// `csph sweep DECK --vary key.path=V1,V2,... [-j N]`: one run directory per value (per
// combination, when --vary is repeated), run as child `csph run` processes, at most N at a time.
#include <string>
#include <vector>

namespace csph::sweep {

struct Options {
  std::string deck;
  std::string out;                // parent directory of the runs (default runs/<deck>_sweep)
  std::vector<std::string> vary;  // "key.path=V1,V2,..."
  std::vector<std::string> sets;  // --set applied to every run
  int jobs = 1;                   // runs at a time
  int threads = 0;                // OpenMP threads per run (0: cores / jobs)
  std::string exe;                // the csph executable to start
};

// One value list of --vary: the key and its values, split at top-level commas (a value may be a
// TOML array or inline table: `bodies.0.velocity=[0,0,1],[0,0,2]`).
struct Axis {
  std::string key;
  std::vector<std::string> values;
};
Axis parse_vary(const std::string& arg);  // throws InputError

// The directory name of one combination: "key=value" joined by "__", with every character
// outside [A-Za-z0-9._=-] replaced by '_'.
std::string run_name(const std::vector<std::pair<std::string, std::string>>& combo);

// Validates every combination's deck (exit 1 before anything runs), then runs them. Returns the
// exit status: 0 all completed, 2 some failed, 3 interrupted.
int run(const Options& o);

}  // namespace csph::sweep
