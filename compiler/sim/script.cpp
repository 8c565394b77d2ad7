// The scripted human's file (compiler/sim/sim.hpp parse_human_script; docs/simulate.md
// "Scripted human").
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/sim/sim.hpp"

namespace rsc {

namespace {

// The index of the element called `name` (objects, locations), or -1.
template <class T>
int index_by_name(const std::vector<T>& v, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::optional<std::vector<ScriptedMove>> parse_human_script(const std::string& text, const std::string& name,
                                                            const Scene& scene, Diagnostics& diags) {
  std::vector<ScriptedMove> out;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  bool ok = true;
  while (std::getline(in, line)) {
    ++no;
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string w0;
    if (!(ls >> w0)) continue;  // blank or comment
    auto bad = [&](const std::string& msg) {
      diags.error({name, no, 1}, msg, "lines read `before N: move OBJECT TARGET`, TARGET a location, `else` or `else X Y`");
      ok = false;
    };
    ScriptedMove m;
    m.line = no;
    std::string nstr, verb, obj, tgt;
    if (w0 != "before" || !(ls >> nstr) || nstr.empty() || nstr.back() != ':' || !(ls >> verb) || verb != "move" ||
        !(ls >> obj >> tgt)) {
      bad("cannot read this line");
      continue;
    }
    nstr.pop_back();
    char* end = nullptr;
    const long n = std::strtol(nstr.c_str(), &end, 10);
    if (nstr.empty() || *end != '\0' || n < 1 || n > 1000000) {
      bad("`" + nstr + "` is not a robot action number (1, 2, ...)");
      continue;
    }
    m.before = static_cast<int>(n);
    m.object = index_by_name(scene.objects, obj);
    if (m.object < 0) {
      bad("unknown object `" + obj + "`");
      continue;
    }
    if (tgt == "else") {
      m.target = -1;
      double x = 0, y = 0;
      if (ls >> x) {
        if (!(ls >> y)) {
          bad("`else X Y` needs two numbers");
          continue;
        }
        m.else_xy = std::array<double, 2>{x, y};
      }
      if (!scene.else_region) {
        bad("the scene has no Else region");
        continue;
      }
    } else {
      m.target = index_by_name(scene.locations, tgt);
      if (m.target < 0) {
        bad("unknown location `" + tgt + "`");
        continue;
      }
    }
    std::string extra;
    if (ls >> extra) {
      bad("unexpected `" + extra + "` at the end of the line");
      continue;
    }
    out.push_back(std::move(m));
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace rsc
