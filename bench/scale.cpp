// bench_scale: the scaling curve of issue 18 (docs/scale.md). For each configuration
// (variant, N, k) it writes the palletising or kitting scene of bench/palletgen.hpp and runs
// `rsc compile` on it in a child process (fork/exec) under a wall-clock timeout and an
// address-space cap (RLIMIT_AS), takes the child's peak RSS from wait4, reads the compile's
// stage lines (`  game   12.345 s  N abstract states, N (state, q) pairs, N game nodes, ...`,
// tool/rsc.cpp) and its outcome line (`WINNING: E_p = ...`), and prints one table row per
// configuration. A compile that fails (refused, timed out, killed, an unknown option) is a
// row with the reason, never a crash of the benchmark. Also writes DIR/scale.tsv and
// DIR/scale.svg (wall time and peak RSS against N, one line per variant and k, log scale).
//
//   bench_scale                               the default matrix (docs/scale.md)
//   bench_scale --config fixed:3-6:1 --config any:8:2 --timeout 120 --mem-gib 4
//   bench_scale -- --game exhaustive          extra arguments for every `rsc compile`
//
// Progress goes to standard error (one line as a configuration starts and one as it ends);
// the table to standard output.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/palletgen.hpp"

namespace {

namespace fs = std::filesystem;
using rsc::palletgen::Variant;

struct Config {
  Variant variant = Variant::Fixed;
  int n = 0, k = 0;
};

struct Stage {
  double seconds = -1;
  std::string sizes;
};

struct Row {
  Config cfg;
  std::string name;
  std::map<std::string, Stage> stages;
  std::optional<std::uint64_t> states, pairs, nodes;
  std::optional<std::uint64_t> estimate;       // a refusal's `estimated size ... (N abstract states`
  std::optional<std::uint64_t> lint_warnings;  // from the `lint` line: `N geometry warning(s)`
  double wall = 0;              // seconds, measured here
  double peak_mib = 0;          // ru_maxrss of the child
  std::uintmax_t output_bytes = 0;
  int exit_code = -1;           // -1: killed by a signal or timed out
  int signal = 0;
  bool timed_out = false;
  std::string verdict;          // WINNING, NOT WINNING, refused, timeout, ...
  std::string e_p;              // as printed, or "-"
  std::string error;            // the first error line, or why the run stopped
  std::string log;

  [[nodiscard]] bool solved() const { return verdict == "WINNING" || verdict == "NOT WINNING"; }
};

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string with_commas(std::uint64_t v) {
  std::string s = std::to_string(v), r;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) r += ',';
    r += s[i];
  }
  return r;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_config(const std::string& s, std::vector<Config>& out, std::string& err) {
  // VARIANT:N[-M]:K
  const auto c1 = s.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : s.find(':', c1 + 1);
  if (c2 == std::string::npos) {
    err = "`" + s + "`: a configuration is VARIANT:N:K or VARIANT:N-M:K, e.g. fixed:3-6:1";
    return false;
  }
  const auto v = rsc::palletgen::variant_from_string(s.substr(0, c1));
  if (!v) {
    err = "`" + s + "`: unknown variant `" + s.substr(0, c1) + "` (use fixed, any or kitting)";
    return false;
  }
  const std::string ns = s.substr(c1 + 1, c2 - c1 - 1), ks = s.substr(c2 + 1);
  int n0 = 0, n1 = 0, k = 0;
  try {
    std::size_t used = 0;
    const auto dash = ns.find('-');
    n0 = std::stoi(ns.substr(0, dash), &used);
    if (used != (dash == std::string::npos ? ns.size() : dash)) throw std::invalid_argument(ns);
    n1 = n0;
    if (dash != std::string::npos) {
      n1 = std::stoi(ns.substr(dash + 1), &used);
      if (used != ns.size() - dash - 1) throw std::invalid_argument(ns);
    }
    k = std::stoi(ks, &used);
    if (used != ks.size()) throw std::invalid_argument(ks);
  } catch (const std::exception&) {
    err = "`" + s + "`: N, M and K must be integers, e.g. fixed:3-6:1";
    return false;
  }
  if (n1 < n0) {
    err = "`" + s + "`: the range " + ns + " is empty";
    return false;
  }
  for (int n = n0; n <= n1; ++n) {
    rsc::palletgen::Params p;
    p.variant = *v;
    p.n = n;
    p.k = k;
    if (std::string e = rsc::palletgen::check(p); !e.empty()) {
      err = "`" + s + "`: " + e;
      return false;
    }
    out.push_back({*v, n, k});
  }
  return true;
}

std::uintmax_t dir_bytes(const fs::path& d) {
  std::uintmax_t total = 0;
  std::error_code ec;
  if (!fs::exists(d, ec)) return 0;
  for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

// The running compile, killed with its process group if the benchmark is interrupted (the
// child is in a group of its own, so a Ctrl-C on the terminal does not reach it).
volatile sig_atomic_t g_child = 0;

void on_signal(int sig) {
  if (g_child > 0) {
    kill(-static_cast<pid_t>(g_child), SIGKILL);
    kill(static_cast<pid_t>(g_child), SIGKILL);
  }
  _exit(128 + sig);
}

// Runs argv in a child with stdout and stderr into `log`, RLIMIT_AS `cap` bytes, killed
// after `timeout` seconds. Fills exit code / signal / timeout / wall / peak RSS.
void run_child(const std::vector<std::string>& args, const std::string& log, double timeout, std::uint64_t cap, Row& row) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    row.error = std::string("fork failed: ") + std::strerror(errno);
    return;
  }
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    setpgid(0, 0);
    struct rlimit rl{static_cast<rlim_t>(cap), static_cast<rlim_t>(cap)};
    setrlimit(RLIMIT_AS, &rl);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    if (in >= 0) dup2(in, 0);
    execv(argv[0], argv.data());
    const char msg[] = "bench_scale: exec failed\n";
    ssize_t ignored = write(2, msg, sizeof msg - 1);
    (void)ignored;
    _exit(127);
  }
  setpgid(pid, pid);  // as the child does: whichever runs first
  g_child = pid;
  int status = 0;
  struct rusage ru{};
  for (;;) {
    const pid_t r = wait4(pid, &status, WNOHANG, &ru);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) {
      row.error = std::string("wait4 failed: ") + std::strerror(errno);
      g_child = 0;
      return;
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el > timeout) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
      }
      row.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(el < 2 ? 5 : 50));
  }
  g_child = 0;
  row.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.peak_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;  // KiB on Linux
  if (WIFEXITED(status)) row.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) row.signal = WTERMSIG(status);
}

// Reads the stage lines, the outcome and the first error of a compile's log.
void parse_log(const std::string& text, Row& row) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // `  %-10s %8.3f s  %s` (tool/rsc.cpp)
    if (line.rfind("  ", 0) == 0) {
      std::istringstream ls(line);
      std::string stage, secs, unit;
      if (ls >> stage >> secs >> unit && unit == "s" && !secs.empty() &&
          secs.find_first_not_of("0123456789.") == std::string::npos) {
        std::string rest;
        std::getline(ls, rest);
        row.stages[stage] = {std::strtod(secs.c_str(), nullptr), trim(rest)};
        continue;
      }
    }
    for (const char* head : {"WINNING: ", "NOT WINNING: "}) {
      if (line.rfind(head, 0) != 0 || !row.verdict.empty()) continue;
      row.verdict = std::string(head).substr(0, std::strlen(head) - 2);
      const auto at = line.find("E_p = ");
      if (at != std::string::npos) {
        const auto e = line.find(' ', at + 6);
        row.e_p = line.substr(at + 6, e == std::string::npos ? std::string::npos : e - at - 6);
      }
    }
    if (row.error.empty()) {
      const auto at = line.find("error: ");
      if (at != std::string::npos) row.error = trim(line.substr(at + 7));
    }
  }
  // A refused game: `estimated size 336216784 nodes (42027098 abstract states x ...`.
  if (const auto at = row.error.find("estimated size "); at != std::string::npos) {
    const auto paren = row.error.find('(', at);
    if (paren != std::string::npos) {
      try {
        std::size_t used = 0;
        const std::uint64_t v = std::stoull(row.error.substr(paren + 1), &used);
        if (row.error.compare(paren + 1 + used, 7, " abstra") == 0) row.estimate = v;
      } catch (const std::exception&) {
      }
    }
  }
  if (const auto l = row.stages.find("lint"); l != row.stages.end()) {
    try {
      row.lint_warnings = std::stoull(l->second.sizes);
    } catch (const std::exception&) {
    }
  }
  // The game line: `N abstract states, N (state, q) pairs, N game nodes, ...`. Read every
  // `NUMBER label` item and take the labels by what they name, so that a reworded line
  // (the on-the-fly solver's `states explored`) still fills the columns.
  const auto g = row.stages.find("game");
  if (g != row.stages.end()) {
    // Items are separated by ", " before a digit (a label may hold a comma: "(state, q) pairs").
    const std::string& t = g->second.sizes;
    std::vector<std::string> items(1);
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t.compare(i, 2, ", ") == 0 && i + 2 < t.size() && std::isdigit(static_cast<unsigned char>(t[i + 2]))) {
        items.emplace_back();
        ++i;
        continue;
      }
      items.back() += t[i];
    }
    for (std::string item : items) {
      item = trim(item);
      std::size_t used = 0;
      std::uint64_t v = 0;
      try {
        v = std::stoull(item, &used);
      } catch (const std::exception&) {
        continue;
      }
      const std::string label = item.substr(used);
      if (label.find("pairs") != std::string::npos) {
        if (!row.pairs) row.pairs = v;
      } else if (label.find("node") != std::string::npos) {
        if (!row.nodes) row.nodes = v;
      } else if (label.find("state") != std::string::npos && label.find("rows") == std::string::npos) {
        if (!row.states) row.states = v;
      }
    }
  }
}

std::string signal_name(int s) {
  switch (s) {
    case SIGKILL: return "SIGKILL";
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGTERM: return "SIGTERM";
    default: return "signal " + std::to_string(s);
  }
}

void classify(Row& row, double timeout, double cap_gib) {
  if (row.timed_out) {
    row.verdict = "timeout";
    row.error = "killed after the " + fixed(timeout, 0) + " s timeout";
    return;
  }
  if (row.solved()) return;
  const bool oom = row.log.find("bad_alloc") != std::string::npos;
  if (oom) {
    row.verdict = "out of memory";
    row.error = "std::bad_alloc under the " + fixed(cap_gib, 1) + " GiB address-space cap (--mem-gib)";
  } else if (row.signal) {
    row.verdict = "killed";
    row.error = signal_name(row.signal) + (row.error.empty() ? "" : ": " + row.error) +
                " (an address-space cap of " + fixed(cap_gib, 1) + " GiB was set)";
  } else {
    switch (row.exit_code) {
      case 0: row.verdict = "ok (no game)"; break;
      case 1: row.verdict = "input error"; break;
      case 2: row.verdict = "usage error"; break;
      case 4: row.verdict = "refused"; break;
      case 5: row.verdict = "output error"; break;
      case 70: row.verdict = "internal error"; break;
      case 127: row.verdict = "exec failed"; break;
      default: row.verdict = "exit " + std::to_string(row.exit_code); break;
    }
    if (row.exit_code != 0 && row.verdict.rfind("exit", 0) != 0)
      row.verdict += " (exit " + std::to_string(row.exit_code) + ")";
  }
  if (row.error.empty() && row.exit_code != 0) {
    // Without a diagnostic: the log's first non-empty line (CLI11's usage errors say what
    // was wrong first, then "Run with --help"), or for a crash its last.
    std::istringstream in(row.log);
    std::string line, first, last;
    while (std::getline(in, line))
      if (!trim(line).empty()) {
        if (first.empty()) first = trim(line);
        last = trim(line);
      }
    row.error = row.signal ? last : first;
  }
}

std::string stage_secs(const Row& r, const char* s) {
  const auto it = r.stages.find(s);
  return it == r.stages.end() ? "-" : fixed(it->second.seconds, 2);
}

std::string opt_count(const std::optional<std::uint64_t>& v) { return v ? with_commas(*v) : "-"; }

std::string config_label(const Config& c) {
  return std::string(rsc::palletgen::to_string(c.variant)) + " N=" + std::to_string(c.n) + " k=" + std::to_string(c.k);
}

void print_table(const std::vector<Row>& rows, std::ostream& os) {
  const std::vector<std::string> head = {"variant", "N",    "k",     "states", "pairs",    "game nodes", "world", "costmap",
                                         "game",    "emit", "total", "wall",   "peak RSS", "verdict",    "E_p"};
  std::vector<std::vector<std::string>> cells;
  for (const Row& r : rows) {
    cells.push_back({rsc::palletgen::to_string(r.cfg.variant), std::to_string(r.cfg.n), std::to_string(r.cfg.k),
                     r.states ? with_commas(*r.states) : r.estimate ? "~" + with_commas(*r.estimate) : "-", opt_count(r.pairs), opt_count(r.nodes), stage_secs(r, "world"),
                     stage_secs(r, "costmap"), stage_secs(r, "game"), stage_secs(r, "emit"), stage_secs(r, "total"),
                     fixed(r.wall, 2), fixed(r.peak_mib, 0) + " MiB", r.verdict, r.e_p.empty() ? "-" : r.e_p});
  }
  // A Markdown table (docs/scale.md takes it as printed), right-aligned numbers.
  std::vector<std::size_t> w(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) {
    w[c] = head[c].size();
    for (const auto& row : cells) w[c] = std::max(w[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& v) {
    os << "|";
    for (std::size_t c = 0; c < v.size(); ++c) {
      const std::string pad(w[c] - v[c].size(), ' ');
      os << " " << (c == 0 || c == 13 ? v[c] + pad : pad + v[c]) << " |";
    }
    os << "\n";
  };
  line(head);
  os << "|";
  for (std::size_t c = 0; c < head.size(); ++c)
    os << (c == 0 || c == 13 ? ":" : "-") << std::string(w[c], '-') << (c == 0 || c == 13 ? "-" : ":") << "|";
  os << "\n";
  for (const auto& row : cells) line(row);
  bool notes = false;
  if (std::any_of(rows.begin(), rows.end(), [](const Row& r) { return !r.states && r.estimate; })) {
    os << "\n~: the refusal's estimate of the abstract states (the game was not built)\n";
    notes = true;
  }
  for (const Row& r : rows)
    if (!r.solved() && !r.error.empty() && r.exit_code != 0) {
      if (!notes) os << "\n";
      notes = true;
      os << "- " << config_label(r.cfg) << ": " << r.verdict << ": " << r.error << "\n";
    }
}

std::string tsv_field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string tsv(const std::vector<Row>& rows) {
  std::ostringstream f;
  f << "variant\tN\tk\tstates\tpairs\tgame_nodes\tscene_s\tdfa_s\tworld_s\tlint_s\tcostmap_s\tgame_s\temit_s\ttotal_s\twall_"
       "s\testimated_states\tlint_warnings\tpeak_rss_mib\toutput_bytes\texit\tverdict\tE_p\terror\tgame_line\tscene\tlog\n";
  for (const Row& r : rows) {
    auto n = [](const std::optional<std::uint64_t>& v) { return v ? std::to_string(*v) : std::string(); };
    auto s = [&](const char* st) {
      const auto it = r.stages.find(st);
      return it == r.stages.end() ? std::string() : fixed(it->second.seconds, 3);
    };
    const auto g = r.stages.find("game");
    f << rsc::palletgen::to_string(r.cfg.variant) << '\t' << r.cfg.n << '\t' << r.cfg.k << '\t' << n(r.states) << '\t'
      << n(r.pairs) << '\t' << n(r.nodes) << '\t' << s("scene") << '\t' << s("dfa") << '\t' << s("world") << '\t'
      << s("lint") << '\t' << s("costmap") << '\t' << s("game") << '\t' << s("emit") << '\t' << s("total") << '\t'
      << fixed(r.wall, 3) << '\t' << n(r.estimate) << '\t' << n(r.lint_warnings) << '\t' << fixed(r.peak_mib, 1) << '\t' << r.output_bytes << '\t'
      << (r.signal ? "signal " + std::to_string(r.signal) : std::to_string(r.exit_code)) << '\t' << tsv_field(r.verdict)
      << '\t' << r.e_p << '\t' << tsv_field(r.solved() ? "" : r.error) << '\t'
      << tsv_field(g == r.stages.end() ? "" : g->second.sizes) << '\t' << r.name << ".rscene" << '\t' << r.name
      << ".log\n";
  }
  return f.str();
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '&') r += "&amp;";
    else if (c == '<') r += "&lt;";
    else if (c == '>') r += "&gt;";
    else r += c;
  }
  return r;
}

// Two log-scale panels against N: wall time (s) and peak RSS (MiB), one polyline per
// (variant, k). Solved runs are filled dots joined by lines; runs that stopped (refused,
// timeout, out of memory) are hollow squares at the time and memory they took, labelled.
std::string plot_svg(const std::vector<Row>& rows, const std::string& title) {
  const double pw = 440, ph = 300, ml = 64, mr = 16, mt = 40, mb = 46, gap = 30;
  const double width = 2 * (ml + pw + mr) + gap, height = mt + ph + mb + 70;
  int nmin = 1000, nmax = -1;
  for (const Row& r : rows) nmin = std::min(nmin, r.cfg.n), nmax = std::max(nmax, r.cfg.n);
  const double xlo = nmin - 0.5, xhi = nmax + 0.5;  // half a step of margin either side
  // Series in first-seen order.
  std::vector<std::pair<Variant, int>> series;
  for (const Row& r : rows) {
    const std::pair<Variant, int> key{r.cfg.variant, r.cfg.k};
    if (std::find(series.begin(), series.end(), key) == series.end()) series.push_back(key);
  }
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << width / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(title) << "</text>\n";
  for (int panel = 0; panel < 2; ++panel) {
    const double x0 = panel * (ml + pw + mr + gap) + ml, y0 = mt;
    auto value = [&](const Row& r) { return panel == 0 ? r.wall : r.peak_mib; };
    double lo = 1e300, hi = 0;
    for (const Row& r : rows) {
      const double v = std::max(value(r), panel == 0 ? 0.01 : 1.0);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (hi <= 0) lo = 1, hi = 10;
    const double d0 = std::floor(std::log10(lo)), d1 = std::max(d0 + 1, std::ceil(std::log10(hi)));
    auto X = [&](double n) { return x0 + (n - xlo) / (xhi - xlo) * pw; };
    auto Y = [&](double v) { return y0 + ph - (std::log10(std::max(v, 1e-9)) - d0) / (d1 - d0) * ph; };
    o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (double d = d0; d <= d1 + 1e-9; ++d) {
      const double y = Y(std::pow(10.0, d));
      o << "<line x1=\"" << x0 << "\" x2=\"" << x0 + pw << "\" y1=\"" << y << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n";
      const double v = std::pow(10.0, d);
      const std::string lab = v >= 1 ? fixed(v, 0) : fixed(v, static_cast<int>(-d));
      o << "<text x=\"" << x0 - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << lab << "</text>\n";
      for (int m = 2; m <= 9 && d < d1; ++m) {
        const double ym = Y(m * v);
        o << "<line x1=\"" << x0 << "\" x2=\"" << x0 + 5 << "\" y1=\"" << ym << "\" y2=\"" << ym << "\" stroke=\"#888\"/>\n";
      }
    }
    for (int n = nmin; n <= nmax; ++n) {
      const double x = X(n);
      o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << y0 + ph << "\" y2=\"" << y0 + ph + 5
        << "\" stroke=\"#444\"/>\n";
      o << "<text x=\"" << x << "\" y=\"" << y0 + ph + 18 << "\" text-anchor=\"middle\">" << n << "</text>\n";
    }
    o << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 + ph + 36 << "\" text-anchor=\"middle\">N (parts)</text>\n";
    o << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 - 8 << "\" text-anchor=\"middle\">"
      << (panel == 0 ? "wall time of rsc compile (s, log scale)" : "peak RSS (MiB, log scale)") << "</text>\n";
    for (std::size_t si = 0; si < series.size(); ++si) {
      const char* col = colours[si % std::size(colours)];
      std::vector<const Row*> pts;
      for (const Row& r : rows)
        if (r.cfg.variant == series[si].first && r.cfg.k == series[si].second) pts.push_back(&r);
      std::stable_sort(pts.begin(), pts.end(), [](const Row* a, const Row* b) { return a->cfg.n < b->cfg.n; });
      std::string poly;
      for (const Row* r : pts)
        if (r->solved()) poly += fixed(X(r->cfg.n), 1) + "," + fixed(Y(value(*r)), 1) + " ";
      if (!poly.empty())
        o << "<polyline points=\"" << poly << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.5\"/>\n";
      for (const Row* r : pts) {
        const double x = X(r->cfg.n), y = Y(std::max(value(*r), panel == 0 ? 0.01 : 1.0));
        if (r->solved()) {
          o << "<circle cx=\"" << fixed(x, 1) << "\" cy=\"" << fixed(y, 1) << "\" r=\"3.5\" fill=\"" << col << "\"><title>"
            << xml_escape(config_label(r->cfg) + ": " + r->verdict) << "</title></circle>\n";
        } else {
          o << "<rect x=\"" << fixed(x - 4, 1) << "\" y=\"" << fixed(y - 4, 1) << "\" width=\"8\" height=\"8\" fill=\"white\" stroke=\""
            << col << "\" stroke-width=\"1.5\"><title>" << xml_escape(config_label(r->cfg) + ": " + r->verdict + ": " + r->error)
            << "</title></rect>\n";
          std::string word = r->verdict.substr(0, r->verdict.find(' '));
          if (r->verdict.rfind("out of memory", 0) == 0) word = "OOM";
          o << "<text x=\"" << fixed(x + 6, 1) << "\" y=\"" << fixed(y - 6, 1) << "\" font-size=\"10\" fill=\"" << col << "\">"
            << xml_escape(word) << "</text>\n";
        }
      }
    }
  }
  // Legend under the panels.
  double lx = ml, ly = mt + ph + mb + 20;
  for (std::size_t si = 0; si < series.size(); ++si) {
    const char* col = colours[si % std::size(colours)];
    o << "<line x1=\"" << lx << "\" x2=\"" << lx + 20 << "\" y1=\"" << ly << "\" y2=\"" << ly << "\" stroke=\"" << col
      << "\" stroke-width=\"2\"/><circle cx=\"" << lx + 10 << "\" cy=\"" << ly << "\" r=\"3.5\" fill=\"" << col << "\"/>\n";
    o << "<text x=\"" << lx + 26 << "\" y=\"" << ly + 4 << "\">" << rsc::palletgen::to_string(series[si].first)
      << ", k = " << series[si].second << "</text>\n";
    lx += 130;
    if (lx > width - 130) lx = ml, ly += 18;
  }
  o << "<text x=\"" << ml << "\" y=\"" << ly + 24
    << "\" font-size=\"11\" fill=\"#444\">filled dots: the compile finished (WINNING or NOT WINNING); hollow squares: it "
       "stopped (refused, timeout, out of memory) after that time and memory</text>\n";
  o << "</svg>\n";
  return o.str();
}

bool write_file(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) return false;
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  return !ec;
}

}  // namespace

int main(int argc, char** argv) {
  // Everything after `--` goes to every `rsc compile`.
  std::vector<std::string> extra;
  int own = argc;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      own = i;
      for (int j = i + 1; j < argc; ++j) extra.emplace_back(argv[j]);
      break;
    }

  CLI::App app{"Compiles palletising and kitting scenes of growing size with `rsc compile` and prints the curve: states, "
               "game nodes, time per stage, peak RSS (docs/scale.md). Arguments after `--` go to every compile."};
  std::vector<std::string> config_args;
  std::string rsc_path = RSC_BINARY, out_dir = "bench_scale_out";
  double timeout = 300, mem_gib = 8;
  std::uint64_t seed = 1;
  int milestones = 0;
  bool keep = false;
  app.add_option("--config", config_args,
                 "VARIANT:N:K or VARIANT:N-M:K (variant fixed, any or kitting), repeatable; default: fixed:3-6:1 "
                 "fixed:5:2 any:3-8:2");
  app.add_option("--rsc", rsc_path, "The rsc binary (default: the one built with this benchmark)");
  app.add_option("--timeout", timeout, "Seconds per configuration before the compile is killed (default 300)")
      ->check(CLI::PositiveNumber);
  app.add_option("--mem-gib", mem_gib, "Address-space cap of the compile, GiB (RLIMIT_AS; default 8)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "planner.seed of the scenes (default 1)");
  app.add_option("--milestones", milestones, "planner.milestones of the scenes (default: the scene default, 2000)")
      ->check(CLI::Range(1, 100000));
  app.add_option("-o,--out", out_dir, "Directory for the scenes, logs, scale.tsv and scale.svg (default bench_scale_out)");
  app.add_flag("--keep-outputs", keep, "Keep each compile's output directory (default: removed after its size is taken)");
  try {
    app.parse(own, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (config_args.empty()) config_args = {"fixed:3-6:1", "fixed:5:2", "any:3-8:2"};
  std::vector<Config> configs;
  for (const std::string& s : config_args) {
    std::string err;
    if (!parse_config(s, configs, err)) {
      std::fprintf(stderr, "bench_scale: --config %s\n", err.c_str());
      return 2;
    }
  }
  std::error_code ec;
  if (!fs::exists(rsc_path, ec)) {
    std::fprintf(stderr, "bench_scale: the rsc binary `%s` does not exist (build the `rsc` target or give --rsc)\n",
                 rsc_path.c_str());
    return 2;
  }
  const fs::path dir = out_dir;
  fs::create_directories(dir / "scenes", ec);
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    std::fprintf(stderr, "bench_scale: cannot create `%s`: %s\n", out_dir.c_str(), ec.message().c_str());
    return 5;
  }
  const std::string examples = std::string(RSC_SOURCE_DIR) + "/examples";
  const std::uint64_t cap = static_cast<std::uint64_t>(mem_gib * 1024.0 * 1024.0 * 1024.0);
  std::string extra_text;
  for (const std::string& a : extra) extra_text += " " + a;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGHUP, on_signal);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    Row row;
    row.cfg = configs[i];
    rsc::palletgen::Params p;
    p.variant = row.cfg.variant;
    p.n = row.cfg.n;
    p.k = row.cfg.k;
    p.seed = seed;
    p.milestones = milestones;
    const rsc::palletgen::Cell cell = rsc::palletgen::generate(p, examples);
    row.name = cell.name;
    const fs::path scene = dir / "scenes" / (cell.name + ".rscene");
    const fs::path log = dir / "logs" / (cell.name + ".log");
    const fs::path outs = dir / "compile" / cell.name;
    const std::string tag = "[" + std::to_string(i + 1) + "/" + std::to_string(configs.size()) + "] " + config_label(row.cfg);
    if (!write_file(scene, cell.text)) {
      std::fprintf(stderr, "bench_scale: cannot write `%s`\n", scene.c_str());
      return 5;
    }
    fs::remove_all(outs, ec);
    std::vector<std::string> args = {rsc_path, "compile", scene.string(), "-o", outs.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::fprintf(stderr, "%s: rsc compile %s%s (E = %s) ...\n", tag.c_str(), scene.filename().c_str(), extra_text.c_str(),
                 fixed(cell.budget, 0).c_str());
    std::fflush(stderr);
    run_child(args, log.string(), timeout, cap, row);
    {
      std::ifstream f(log, std::ios::binary);
      std::ostringstream ss;
      ss << f.rdbuf();
      row.log = ss.str();
    }
    parse_log(row.log, row);
    classify(row, timeout, mem_gib);
    row.output_bytes = dir_bytes(outs);
    if (!keep) fs::remove_all(outs, ec);
    std::string done = tag + ": " + row.verdict;
    if (!row.e_p.empty()) done += ", E_p = " + row.e_p;
    done += ", " + fixed(row.wall, 1) + " s, " + fixed(row.peak_mib, 0) + " MiB";
    if (row.states) done += ", " + with_commas(*row.states) + " states";
    if (row.lint_warnings && *row.lint_warnings > 0)
      done += ", " + std::to_string(*row.lint_warnings) + " geometry warning(s) (see " + log.string() + ")";
    if (!row.solved() && !row.error.empty()) done += " - " + row.error;
    std::fprintf(stderr, "%s\n", done.c_str());
    std::fflush(stderr);
    rows.push_back(std::move(row));
  }

  print_table(rows, std::cout);
  if (!write_file(dir / "scale.tsv", tsv(rows))) {
    std::fprintf(stderr, "bench_scale: cannot write `%s`\n", (dir / "scale.tsv").c_str());
    return 5;
  }
  const std::string title = "rsc compile on palletising/kitting scenes (bench_scale" + extra_text + ")";
  if (!write_file(dir / "scale.svg", plot_svg(rows, title))) {
    std::fprintf(stderr, "bench_scale: cannot write `%s`\n", (dir / "scale.svg").c_str());
    return 5;
  }
  std::cout << "\nwrote " << (dir / "scale.tsv").string() << ", " << (dir / "scale.svg").string() << " (scenes in "
            << (dir / "scenes").string() << ", compile logs in " << (dir / "logs").string() << ")\n";
  return 0;
}
