// Reproduces the experiments of He et al. (RA-L 2019) Sec. VI: the arch and line scenarios
// under both cost-map algorithms, N seeds each, and the line scenario with 0..4 extra
// obstacles (Fig. 4). Prints the figures and writes docs/reproduction.md with the paper's
// numbers beside ours, and docs/reproduction_fig4.svg.
//
//   bench_reproduce [--runs N] [--out DIR] [--threads T]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/driver/pipeline.hpp"

namespace {

struct Sample {
  double seconds = 0;  // abstraction construction: world + costmap (+ game)
  double abstraction_seconds = 0;
  double value = 0;
  bool winning = false;
  bool ok = false;
};

struct Stat {
  double mean = 0, sd = 0;
  int n = 0;
};

Stat stat(const std::vector<double>& xs) {
  Stat s;
  s.n = static_cast<int>(xs.size());
  if (xs.empty()) return s;
  for (double x : xs) s.mean += x;
  s.mean /= static_cast<double>(xs.size());
  for (double x : xs) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = xs.size() > 1 ? std::sqrt(s.sd / static_cast<double>(xs.size() - 1)) : 0;
  return s;
}

std::string pm(const Stat& s, int prec = 1) {
  if (s.n == 0) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", prec, s.mean, prec, s.sd);
  return buf;
}

Sample run(const std::string& scene, const std::string& algorithm, std::uint64_t seed, int threads) {
  rsc::CompileOptions o;
  o.algorithm = algorithm;
  o.seed = seed;
  o.threads = threads;
  rsc::Diagnostics diags;
  rsc::SourceMap sources;
  auto t0 = std::chrono::steady_clock::now();
  auto c = rsc::compile_in_memory(scene, o, diags, sources);
  Sample s;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& st : c->stages)
    if (st.stage == "world" || st.stage == "costmap") s.abstraction_seconds += st.seconds;
  if (c->solution) {
    s.ok = true;
    s.value = c->solution->value;
    s.winning = c->solution->winning;
  } else {
    diags.sort();
    std::fputs(diags.render(sources).c_str(), stderr);
  }
  return s;
}

struct Row {
  std::string scenario, algorithm;
  std::vector<Sample> samples;
  [[nodiscard]] Stat time() const {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.abstraction_seconds);
    return stat(v);
  }
  [[nodiscard]] Stat total() const {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.seconds);
    return stat(v);
  }
  [[nodiscard]] Stat value() const {
    std::vector<double> v;
    for (const auto& s : samples)
      if (s.ok && std::isfinite(s.value)) v.push_back(s.value);
    return stat(v);
  }
  [[nodiscard]] int finite() const {
    int n = 0;
    for (const auto& s : samples) n += (s.ok && std::isfinite(s.value)) ? 1 : 0;
    return n;
  }
  [[nodiscard]] int winning() const {
    int n = 0;
    for (const auto& s : samples) n += s.winning ? 1 : 0;
    return n;
  }
};

std::string fig4_svg(const std::vector<Row>& sg, const std::vector<Row>& rec) {
  // Two panels: abstraction time and E_p against the number of obstacles, mean ± sd.
  const int W = 760, H = 320, pad = 50, pw = (W - 3 * pad) / 2, ph = H - 2 * pad;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int panel = 0; panel < 2; ++panel) {
    double ymax = 0;
    for (const auto* rows : {&sg, &rec})
      for (const Row& r : *rows) {
        Stat s = panel == 0 ? r.time() : r.value();
        if (s.n) ymax = std::max(ymax, s.mean + s.sd);
      }
    if (ymax <= 0) ymax = 1;
    ymax *= 1.15;
    int x0 = pad + panel * (pw + pad), y0 = pad;
    o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    o << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 - 10 << "\" text-anchor=\"middle\">"
      << (panel == 0 ? "abstraction time (s)" : "resource bound E_p") << "</text>\n";
    o << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 + ph + 32 << "\" text-anchor=\"middle\">obstacles</text>\n";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", ymax);
    o << "<text x=\"" << x0 - 4 << "\" y=\"" << y0 + 4 << "\" text-anchor=\"end\">" << buf << "</text>\n";
    o << "<text x=\"" << x0 - 4 << "\" y=\"" << y0 + ph << "\" text-anchor=\"end\">0</text>\n";
    std::size_t n = std::max(sg.size(), rec.size());
    auto px = [&](std::size_t i) { return x0 + 20 + (n > 1 ? static_cast<double>(i) * (pw - 40) / static_cast<double>(n - 1) : 0); };
    auto py = [&](double v) { return y0 + ph - v / ymax * ph; };
    for (std::size_t i = 0; i < n; ++i)
      o << "<text x=\"" << px(i) << "\" y=\"" << y0 + ph + 15 << "\" text-anchor=\"middle\">" << i << "</text>\n";
    int series = 0;
    for (const auto* rows : {&sg, &rec}) {
      const char* color = series == 0 ? "#d62728" : "#1f77b4";
      std::string pts;
      for (std::size_t i = 0; i < rows->size(); ++i) {
        Stat s = panel == 0 ? (*rows)[i].time() : (*rows)[i].value();
        if (!s.n) continue;
        double x = px(i) + (series == 0 ? -3 : 3);
        o << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << py(s.mean - s.sd) << "\" y2=\"" << py(s.mean + s.sd)
          << "\" stroke=\"" << color << "\"/>\n";
        o << "<circle cx=\"" << x << "\" cy=\"" << py(s.mean) << "\" r=\"3\" fill=\"" << color << "\"/>\n";
        pts += std::to_string(x) + "," + std::to_string(py(s.mean)) + " ";
      }
      o << "<polyline points=\"" << pts << "\" fill=\"none\" stroke=\"" << color << "\"/>\n";
      o << "<text x=\"" << x0 + 8 << "\" y=\"" << y0 + 14 + 13 * series << "\" fill=\"" << color << "\">"
        << (series == 0 ? "start-goal (Alg. 2)" : "recursive (Alg. 3)") << "</text>\n";
      ++series;
    }
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 10, threads = 0;
  std::string out = std::string(RSC_SOURCE_DIR) + "/docs";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_reproduce [--runs N] [--out DIR] [--threads T]\n");
      return 2;
    }
  }
  const std::string ex = std::string(RSC_SOURCE_DIR) + "/examples/";
  auto measure = [&](const std::string& name, const std::string& file, const std::string& alg) {
    Row r{name, alg, {}};
    for (int s = 1; s <= runs; ++s) {
      r.samples.push_back(run(ex + file, alg, static_cast<std::uint64_t>(s), threads));
      const Sample& x = r.samples.back();
      std::printf("%-18s %-10s seed %2d  abstraction %7.2f s  total %7.2f s  E_p %9.2f  %s\n", name.c_str(), alg.c_str(), s,
                  x.abstraction_seconds, x.seconds, x.value, x.winning ? "winning" : "not winning");
      std::fflush(stdout);
    }
    return r;
  };
  std::vector<Row> main_rows;
  for (const char* scen : {"arch", "line"})
    for (const char* alg : {"start-goal", "recursive"})
      main_rows.push_back(measure(scen, std::string(scen) + ".rscene", alg));
  std::vector<Row> sg, rec;
  for (int k = 0; k <= 4; ++k) {
    std::string file = k == 0 ? "line.rscene" : "line_obstacles_" + std::to_string(k) + ".rscene";
    if (!std::filesystem::exists(ex + file)) continue;
    if (k == 0) {
      sg.push_back(main_rows[2]);
      rec.push_back(main_rows[3]);
      continue;
    }
    sg.push_back(measure("line+" + std::to_string(k) + " obstacles", file, "start-goal"));
    rec.push_back(measure("line+" + std::to_string(k) + " obstacles", file, "recursive"));
  }

  std::ostringstream md;
  md << "# Reproduction of the paper's experiments (Sec. VI)\n\n"
     << "Written by `bench_reproduce --runs " << runs << "` (bench/reproduce.cpp). Each configuration is compiled "
     << runs << " times with seeds 1.." << runs
     << " (roadmaps and Else samples depend on the seed). *Abstraction time* is the world and costmap "
        "stages (the paper's \"abstraction computation\"); *total* adds the DFA, the game and the strategy. "
        "Machine: 2 cores. The paper used MoveIt!/OMPL on a 2018 desktop.\n\n"
     << "| scenario | algorithm | abstraction time (s) | total (s) | E_p | finite / winning of " << runs
     << " | paper: time (s) | paper: E_p |\n|---|---|---|---|---|---|---|---|\n";
  const char* paper_time[] = {"— (fails)", "485.0 ± 68.3", "79.1 ± 4.8", "449.7 ± 22.9"};
  const char* paper_value[] = {"no solution", "313.5 ± 46.3", "593.4 ± 37.6", "559.6 ± 34.7"};
  for (std::size_t i = 0; i < main_rows.size(); ++i) {
    const Row& r = main_rows[i];
    md << "| " << r.scenario << " | " << r.algorithm << " | " << pm(r.time(), 2) << " | " << pm(r.total(), 2) << " | "
       << pm(r.value()) << " | " << r.finite() << " / " << r.winning() << " | " << paper_time[i] << " | "
       << paper_value[i] << " |\n";
  }
  md << "\n## Line with extra obstacles (Fig. 4)\n\n| obstacles | start-goal time (s) | start-goal E_p | recursive time (s) | "
        "recursive E_p |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < sg.size(); ++k)
    md << "| " << k << " | " << pm(sg[k].time(), 2) << " | " << pm(sg[k].value()) << " | " << pm(rec[k].time(), 2)
       << " | " << pm(rec[k].value()) << " |\n";
  md << "\n![Fig. 4 reproduced](reproduction_fig4.svg)\n";
  std::filesystem::create_directories(out);
  std::ofstream(out + "/reproduction_data.md") << md.str();
  std::ofstream(out + "/reproduction_fig4.svg") << fig4_svg(sg, rec);
  std::fputs(md.str().c_str(), stdout);
  std::printf("wrote %s/reproduction_data.md and %s/reproduction_fig4.svg\n", out.c_str(), out.c_str());
  return 0;
}
