// A minimal controller loop over the rsc runtime (docs/runtime.md): load a .rstrat, play a
// scripted symbolic episode and print every decision.
//
//   controller TABLE.rstrat [STEP:OBJECT:PLACE ...]
//
// Each STEP:OBJECT:PLACE is a scripted human move made before robot step STEP (PLACE is a
// location name or "else"). The "robot" executes each action perfectly: its successor state
// is what the next observation shows. Exit 0 when the task is done, 1 otherwise.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "rsc/executive.hpp"

namespace {

struct HumanMove {
  int step = 0;
  std::uint32_t object = 0;
  std::uint32_t place = 0;  // LocCode
};

bool parse_move(const rsc::rt::StrategyTable& t, const std::string& s, HumanMove* m) {
  const auto a = s.find(':'), b = s.rfind(':');
  if (a == std::string::npos || a == b) return false;
  m->step = std::atoi(s.substr(0, a).c_str());
  const std::string obj = s.substr(a + 1, b - a - 1), place = s.substr(b + 1);
  bool found = false;
  for (std::uint32_t i = 0; i < t.objects.size(); ++i)
    if (t.objects[i] == obj) m->object = i, found = true;
  if (!found) return false;
  if (place == "else") {
    m->place = static_cast<std::uint32_t>(t.locations.size());
    return true;
  }
  for (std::uint32_t l = 0; l < t.locations.size(); ++l)
    if (t.locations[l] == place) return m->place = l, true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s TABLE.rstrat [STEP:OBJECT:PLACE ...]\n", argv[0]);
    return 2;
  }
  rsc::rt::LoadResult loaded = rsc::rt::load_table_file(argv[1]);
  if (!loaded.ok()) {
    std::fprintf(stderr, "error: %s (%s)\n", loaded.message.c_str(), rsc::rt::to_string(loaded.error));
    return 2;
  }
  const rsc::rt::StrategyTable& t = loaded.table;
  std::vector<HumanMove> script;
  for (int i = 2; i < argc; ++i) {
    HumanMove m;
    if (!parse_move(t, argv[i], &m)) {
      std::fprintf(stderr, "error: bad human move '%s' (STEP:OBJECT:PLACE)\n", argv[i]);
      return 2;
    }
    script.push_back(m);
  }
  std::printf("%s", rsc::rt::describe_table(t).c_str());

  rsc::rt::Executive ex(t);
  rsc::rt::AbstractState world = ex.state();  // what the sensors would report
  for (int step = 0; step < 100; ++step) {
    for (const HumanMove& m : script) {
      if (m.step != step) continue;
      bool occupied = false;  // a human cannot put an object where another one stands
      for (std::uint32_t j = 0; j < world.loc.size(); ++j)
        occupied = occupied || (j != m.object && m.place < t.locations.size() && world.loc[j] == m.place);
      if (world.loc[m.object] > t.locations.size() || occupied) {
        std::printf("step %d: human move of %s skipped (held, or target occupied)\n", step, t.objects[m.object].c_str());
        continue;
      }
      world.loc[m.object] = m.place;
      if (world.ee.kind == rsc::rt::EeKind::At && world.ee.object == m.object) world.ee = rsc::rt::Ee::elsewhere();
      std::vector<int> locs(world.loc.begin(), world.loc.end());
      rsc::rt::ObserveResult r = ex.observe_symbolic(locs, world.ee);
      if (!r.ok) {
        std::printf("step %d: observation refused: %s\n", step, r.error.c_str());
        return 1;
      }
      std::printf("step %d: human moved %s; human moves so far %u\n", step, t.objects[m.object].c_str(),
                  ex.human_moves());
    }
    rsc::rt::Decision d = ex.next();
    std::printf("step %d: %s %s  bound %.4g  humans %u  q %u%s%s\n", step, rsc::rt::to_string(d.status),
                d.name.c_str(), d.value, d.human_moves, d.q, d.reason.empty() ? "" : "  -- ", d.reason.c_str());
    if (d.status == rsc::rt::DecisionStatus::Done) {
      std::printf("result: done\n");
      return 0;
    }
    if (d.status == rsc::rt::DecisionStatus::NoAction) {
      std::printf("result: no action\n");
      return 1;
    }
    if (!d.motion.empty()) std::printf("        witness motion: %zu waypoints\n", d.motion.size());
    // "execute" the action, then observe its successor
    world = *ex.apply(world, d.action);
    std::vector<int> locs(world.loc.begin(), world.loc.end());
    rsc::rt::ObserveResult r = ex.observe_symbolic(locs, world.ee);
    if (!r.ok) {
      std::printf("step %d: observation refused: %s\n", step, r.error.c_str());
      return 1;
    }
  }
  std::printf("result: step limit\n");
  return 1;
}
