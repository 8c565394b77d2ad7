// Prints, for every row of cases.tsv, the time to parse and build the minimal DFA, its
// size against the expected size, and the totals. Not a test: it prints figures.
// Usage: bench_dfa [cases.tsv] [repeats]   (each row is built `repeats` times, the best
// time is reported; the first pass alone is reported as "single pass").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"

namespace {

struct Row {
  int line = 0;
  int states = 0;
  int accepting = 0;
  std::string formula;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : RSC_LTLF_CASES;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bench_dfa: cannot read %s\n", path.c_str());
    return 2;
  }
  std::vector<Row> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t t1 = line.find('\t');
    const std::size_t t2 = t1 == std::string::npos ? t1 : line.find('\t', t1 + 1);
    if (line.empty() || line[0] == '#' || t2 == std::string::npos) continue;
    rows.push_back({n, std::atoi(line.substr(0, t1).c_str()), std::atoi(line.substr(t1 + 1, t2 - t1 - 1).c_str()),
                    line.substr(t2 + 1)});
  }
  std::printf("%5s %7s %7s %6s %10s  %s\n", "line", "states", "accept", "atoms", "best_ms", "formula");
  double total_best = 0, total_first = 0, worst = 0;
  int mismatches = 0;
  for (const Row& r : rows) {
    double best = 1e300;
    rsc::Dfa dfa;
    bool failed = false;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      rsc::FormulaManager fm;
      rsc::Diagnostics diags;
      rsc::ParseResult p = rsc::parse_ltlf(r.formula, fm, diags);
      if (p.formula.is_null()) {
        failed = true;
        break;
      }
      dfa = rsc::build_dfa(p.formula, fm, diags).value_or(rsc::Dfa{});  // empty: num_states 0, not ok
      const double ms = ms_since(t0);
      if (k == 0) total_first += ms;
      best = std::min(best, ms);
    }
    const bool ok = !failed && static_cast<int>(dfa.num_states) == r.states &&
                    static_cast<int>(dfa.accepting_count()) == r.accepting;
    if (!ok) ++mismatches;
    total_best += failed ? 0 : best;
    worst = std::max(worst, failed ? 0 : best);
    std::string shown = r.formula.size() > 60 ? r.formula.substr(0, 57) + "..." : r.formula;
    std::printf("%5d %7u %7zu %6zu %10.3f  %s%s\n", r.line, dfa.num_states, dfa.accepting_count(), dfa.atoms.size(),
                failed ? 0.0 : best, shown.c_str(), ok ? "" : "   <-- MISMATCH with cases.tsv");
  }
  std::printf("rows %zu, mismatches %d, total (best of %d) %.1f ms, single pass %.1f ms, slowest row %.1f ms\n",
              rows.size(), mismatches, repeats, total_best, total_first, worst);
  return mismatches == 0 ? 0 : 1;
}
