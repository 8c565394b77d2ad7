// LTLf -> minimal DFA at scale (docs/ltlf.md "Performance"): for `F p1 & ... & F pn`
// (n = 8 .. 16, 2^n states), `F(p1 & ... & pn)` and a G/U-heavy formula, prints the DFA
// states, the wall time of parse + build, the CPU time (user + system) and peak RSS of the
// process that built it, and the peak RSS per DFA state. Each case runs in its own child
// process (fork, then wait4's rusage), so the peak RSS and CPU time are that case's alone.
// The load average is printed first: on a shared machine the wall time follows it, the CPU
// time does not. Not a test: it prints figures.
// Usage: bench_dfa_scale [--explicit] [max_n]
//   --explicit  also materialise the explicit edge list (DfaOptions::explicit_edges), as
//               the JSON/DOT writers and the tests read it; without it the DFA keeps only
//               its shared transition diagram (Dfa::step, Dfa::edges_of).
//   max_n       largest n of the conjunction family (default 16).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <cstring>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"

namespace {

struct Case {
  std::string name;
  std::string formula;
};

std::string conj_of_eventualities(int n) {
  std::string s;
  for (int i = 1; i <= n; ++i) s += (i > 1 ? " & F p" : "F p") + std::to_string(i);
  return s;
}

std::string eventually_conj(int n) {
  std::string s = "F(";
  for (int i = 1; i <= n; ++i) s += (i > 1 ? " & p" : "p") + std::to_string(i);
  return s + ")";
}

// Request/response pairs with until-obligations and global invariants: every r_i is
// answered by g_i, with no new r_i before it, and the g_i never overlap.
std::string g_u_heavy(int n) {
  std::string s;
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    s += (i > 1 ? " & " : "") + ("G(r" + k + " -> X(!r" + k + " U g" + k + "))");
  }
  for (int i = 1; i < n; ++i) {
    s += " & G(!(g" + std::to_string(i) + " & g" + std::to_string(i + 1) + "))";
  }
  return s;
}

struct Result {
  std::uint32_t states = 0;
  std::uint64_t edges = 0;
  double ms = 0;
  double cpu_s = 0;  // user + system of the child up to the end of the build
  int ok = 0;
};

// Runs one case in a child; returns false if the child failed.
double cpu_seconds(const rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
}

bool run_child(const Case& c, bool explicit_edges, Result& r, long& maxrss_kb) {
  int fd[2];
  if (pipe(fd) != 0) return false;
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    close(fd[0]);
    Result res;
    const auto t0 = std::chrono::steady_clock::now();
    rsc::FormulaManager fm;
    rsc::Diagnostics diags;
    rsc::ParseResult p = rsc::parse_ltlf(c.formula, fm, diags);
    if (!p.formula.is_null()) {
      rsc::DfaOptions opts;
      opts.explicit_edges = explicit_edges;
      std::optional<rsc::Dfa> dfa = rsc::build_dfa(p.formula, fm, diags, opts);
      res.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      rusage self{};
      getrusage(RUSAGE_SELF, &self);
      res.cpu_s = cpu_seconds(self);
      if (dfa) {  // edges counted after the clocks stop (its small tables add little to the peak)
        res.ok = 1;
        res.states = dfa->num_states;
        res.edges = dfa->edge_count();
      }
    }
    const ssize_t w = write(fd[1], &res, sizeof res);
    _exit(w == static_cast<ssize_t>(sizeof res) ? 0 : 1);
  }
  close(fd[1]);
  const ssize_t got = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) return false;
  maxrss_kb = ru.ru_maxrss;
  return got == static_cast<ssize_t>(sizeof r) && WIFEXITED(status) && WEXITSTATUS(status) == 0 && r.ok == 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool explicit_edges = false;
  int max_n = 16;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--explicit") == 0) {
      explicit_edges = true;
    } else {
      max_n = std::atoi(argv[i]);
      if (max_n < 1 || max_n > 24) {
        std::fprintf(stderr, "usage: bench_dfa_scale [--explicit] [max_n <= 24]\n");
        return 2;
      }
    }
  }
  std::vector<Case> cases;
  cases.push_back({"empty process (baseline)", "p1"});
  for (int n = 8; n <= max_n; n += 2) cases.push_back({"F p1 & ... & F p" + std::to_string(n), conj_of_eventualities(n)});
  cases.push_back({"F(p1 & ... & p" + std::to_string(max_n) + ")", eventually_conj(max_n)});
  cases.push_back({"G(r -> X(!r U g)) x 8, G(!(g & g')) x 7", g_u_heavy(8)});
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  std::printf("edges: %s; load average %.2f on %ld cores\n",
              explicit_edges ? "explicit list materialised (DfaOptions::explicit_edges)" : "shared transition diagram only",
              load[0], sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("%-42s %8s %10s %10s %8s %11s %10s\n", "formula", "states", "edges", "wall_ms", "cpu_s", "peak_rss_MB",
              "B/state");
  int failures = 0;
  for (const Case& c : cases) {
    Result r;
    long kb = 0;
    if (!run_child(c, explicit_edges, r, kb)) {
      std::printf("%-42s   failed (limit or error)\n", c.name.c_str());
      ++failures;
      continue;
    }
    std::printf("%-42s %8u %10llu %10.1f %8.2f %11.1f %10.0f\n", c.name.c_str(), r.states,
                static_cast<unsigned long long>(r.edges), r.ms, r.cpu_s, static_cast<double>(kb) / 1024.0,
                static_cast<double>(kb) * 1024.0 / r.states);
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
