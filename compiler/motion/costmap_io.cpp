// Costmap output: JSON table, DOT graph and text report (deterministic byte for byte).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "compiler/motion/motion.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

std::string position_name(const Costmap& cm, const Scene* scene, std::uint32_t p) {
  if (p < cm.num_locations)
    return scene && p < scene->locations.size() ? scene->locations[p].name : "location#" + std::to_string(p);
  return "else#" + std::to_string(p - cm.num_locations);
}

std::string grasp_name(const Scene* scene, std::uint32_t g) {
  return scene && g < scene->grasps.size() ? scene->grasps[g].name : "grasp#" + std::to_string(g);
}

std::string endpoint_name(const Costmap& cm, const Scene* scene, std::uint32_t e) {
  if (e == 0) return "home";
  const std::uint32_t p = (e - 1) / cm.num_grasps, g = (e - 1) % cm.num_grasps;
  return position_name(cm, scene, p) + ":" + grasp_name(scene, g);
}

std::string config_json(const Config& q) {
  std::string s = "[";
  for (std::size_t j = 0; j < q.size(); ++j) { s += (j ? "," : ""); s += json_number(q[j], 10); }
  return s + "]";
}

std::string cond_text(const Costmap& cm, const Scene* scene, const std::vector<std::uint32_t>& cond) {
  std::string s;
  for (std::size_t i = 0; i < cond.size(); ++i) { s += (i ? "," : ""); s += position_name(cm, scene, cond[i]); }
  return s;
}

}  // namespace

std::string costmap_to_json(const Costmap& cm, const Scene& scene) {
  const std::uint32_t E = cm.endpoints();
  std::string o = "{\"format\":\"rsc-costmap/1\"";
  o += ",\"algorithm\":" + json_quote(algorithm_name(cm.algorithm));
  o += ",\"planner\":{\"milestones\":" + std::to_string(scene.planner.milestones) +
       ",\"neighbors\":" + std::to_string(scene.planner.neighbors) + ",\"seed\":" + std::to_string(scene.planner.seed) +
       ",\"resolution\":" + json_number(scene.planner.resolution, 6) + "}";
  {
    const char* metric = "L2";
    switch (scene.costs.metric) {
      case CostSpec::Metric::L2: metric = "L2"; break;
      case CostSpec::Metric::L1: metric = "L1"; break;
      case CostSpec::Metric::Max: metric = "Max"; break;
    }
    o += ",\"costs\":{\"per_radian\":" + json_number(scene.costs.per_radian, 6) + ",\"metric\":" + json_quote(metric) +
         ",\"joint_weights\":" + config_json(scene.costs.joint_weights) + "}";
  }
  o += ",\"dof\":" + std::to_string(cm.dof) + ",\"home\":" + config_json(cm.home);
  o += ",\"positions\":[";
  for (std::uint32_t p = 0; p < cm.num_positions; ++p) { o += (p ? "," : ""); o += json_quote(position_name(cm, &scene, p)); }
  o += "],\"grasps\":[";
  for (std::uint32_t g = 0; g < cm.num_grasps; ++g) { o += (g ? "," : ""); o += json_quote(grasp_name(&scene, g)); }
  o += "],\"object_shape\":[";
  for (std::size_t i = 0; i < cm.object_shape.size(); ++i) { o += (i ? "," : ""); o += std::to_string(cm.object_shape[i]); }
  o += "],\"roadmaps\":[";
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    const auto& ri = cm.roadmaps[r];
    o += std::string(r ? "," : "") + "{\"name\":" + json_quote(ri.name) + ",\"shape\":" + std::to_string(ri.shape) +
         ",\"grasp\":" + (ri.grasp < 0 ? std::string("null") : json_quote(grasp_name(&scene, static_cast<std::uint32_t>(ri.grasp)))) +
         ",\"milestones\":" + std::to_string(ri.milestones) + ",\"edges\":" + std::to_string(ri.edges) + "}";
  }
  o += "],\"pregrasp\":[";
  bool first = true;
  for (std::uint32_t p = 0; p < cm.num_positions; ++p)
    for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
      const std::size_t k = static_cast<std::size_t>(p) * cm.num_grasps + g;
      o += std::string(first ? "" : ",") + "{\"position\":" + json_quote(position_name(cm, &scene, p)) +
           ",\"grasp\":" + json_quote(grasp_name(&scene, g)) + ",\"config\":" +
           (k < cm.pregrasp.size() && cm.pregrasp[k] ? config_json(*cm.pregrasp[k]) : std::string("null")) + "}";
      first = false;
    }
  o += "],\"primitives\":[";
  first = true;
  const std::size_t n_obj = cm.object_shape.size();
  for (std::size_t i = 0; i < n_obj; ++i)
    for (std::uint32_t p = 0; p < cm.num_positions; ++p)
      for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
        const std::size_t k = (i * cm.num_positions + p) * cm.num_grasps + g;
        if (k >= cm.grasp_ok.size() || (!cm.grasp_ok[k] && !cm.place_ok[k])) continue;
        o += std::string(first ? "" : ",") + "{\"object\":" +
             json_quote(i < scene.objects.size() ? scene.objects[i].name : std::to_string(i)) +
             ",\"position\":" + json_quote(position_name(cm, &scene, p)) + ",\"grasp\":" + json_quote(grasp_name(&scene, g)) +
             ",\"grasp_ok\":" + (cm.grasp_ok[k] ? "true" : "false") + ",\"place_ok\":" + (cm.place_ok[k] ? "true" : "false") +
             "}";
        first = false;
      }
  o += "],\"entries\":[";
  first = true;
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r)
    for (std::uint32_t a = 0; a < E; ++a)
      for (std::uint32_t b = 0; b < E; ++b) {
        if ((r * E + a) * E + b >= cm.rules.size()) continue;
        const auto& rules = cm.at(r, a, b);
        if (rules.empty()) continue;
        o += std::string(first ? "" : ",") + "\n{\"roadmap\":" + json_quote(cm.roadmaps[r].name) +
             ",\"from\":" + json_quote(endpoint_name(cm, &scene, a)) + ",\"to\":" + json_quote(endpoint_name(cm, &scene, b)) +
             ",\"rules\":[";
        for (std::size_t k = 0; k < rules.size(); ++k) {
          o += std::string(k ? "," : "") + "{\"cond\":[";
          for (std::size_t c = 0; c < rules[k].cond.size(); ++c)
            { o += (c ? "," : ""); o += json_quote(position_name(cm, &scene, rules[k].cond[c])); }
          o += "],\"cost\":" + json_number(rules[k].cost, 6) + ",\"path\":" + std::to_string(rules[k].path) + "}";
        }
        o += "]}";
        first = false;
      }
  o += "],\n\"paths\":[";
  for (std::size_t i = 0; i < cm.paths.size(); ++i) {
    o += std::string(i ? ",\n" : "\n") + "[";
    for (std::size_t w = 0; w < cm.paths[i].size(); ++w) { o += (w ? "," : ""); o += config_json(cm.paths[i][w]); }
    o += "]";
  }
  o += "]}\n";
  return o;
}

std::string costmap_to_dot(const Costmap& cm, const Scene& scene, std::size_t max_edges, std::size_t* dropped) {
  if (dropped != nullptr) *dropped = 0;
  // Nodes: home and every position; an edge between two nodes carries the cheapest
  // unconditional free-hand cost over their grasps, and the cheapest conditional rule
  // below it with its condition. Both directions are the same (witnesses are reversed).
  const std::uint32_t P = cm.num_positions, G = cm.num_grasps;
  std::string o = "graph costmap {\n  graph [label=" + dot_quote(scene.name + " costmap (free hand, " +
                                                             algorithm_name(cm.algorithm) + ")") +
                  ", fontsize=12];\n  node [shape=ellipse, fontsize=11];\n  edge [fontsize=9];\n";
  o += "  home [shape=box];\n";
  for (std::uint32_t p = 0; p < P; ++p)
    o += "  p" + std::to_string(p) + " [label=" + dot_quote(position_name(cm, &scene, p)) +
         (cm.is_else(p) ? ", style=dashed" : "") + "];\n";
  if (cm.roadmaps.empty() || cm.rules.empty()) return o + "}\n";
  struct Edge {
    bool home;    // an edge of home
    double cost;  // least cost, unconditional or not
    std::string line;
  };
  std::vector<Edge> edges;
  auto node = [](int p) {
    std::string n = p < 0 ? "home" : "p";
    if (p >= 0) n += std::to_string(p);
    return n;
  };
  for (int pa = -1; pa < static_cast<int>(P); ++pa)
    for (int pb = pa + 1; pb < static_cast<int>(P); ++pb) {
      double uncond = std::numeric_limits<double>::infinity();
      double cond_cost = std::numeric_limits<double>::infinity();
      std::vector<std::uint32_t> cond;
      std::vector<std::uint32_t> as, bs;
      if (pa < 0) {
        as.push_back(0);
      } else {
        for (std::uint32_t g = 0; g < G; ++g) as.push_back(cm.endpoint(static_cast<std::uint32_t>(pa), g));
      }
      for (std::uint32_t g = 0; g < G; ++g) bs.push_back(cm.endpoint(static_cast<std::uint32_t>(pb), g));
      for (std::uint32_t a : as)
        for (std::uint32_t b : bs)
          for (const auto& rule : cm.at(0, a, b)) {
            if (rule.cond.empty()) {
              uncond = std::min(uncond, rule.cost);
            } else if (rule.cost < cond_cost || (rule.cost == cond_cost && rule.cond < cond)) {
              cond_cost = rule.cost;
              cond = rule.cond;
            }
          }
      if (!std::isfinite(uncond) && !std::isfinite(cond_cost)) continue;
      std::string label = std::isfinite(uncond) ? json_number(uncond, 3) : std::string("-");
      const bool show_cond = std::isfinite(cond_cost) && cond_cost < uncond;
      if (show_cond) {
        label += "\n";
        label += json_number(cond_cost, 3);
        label += " if free: ";
        label += cond_text(cm, &scene, cond);
      }
      std::string line = "  ";
      line += node(pa);
      line += " -- ";
      line += node(pb);
      line += " [label=";
      line += dot_quote(label);
      line += std::isfinite(uncond) ? "" : ", style=dashed";
      line += "];\n";
      edges.push_back({pa < 0, std::min(uncond, cond_cost), std::move(line)});
    }
  // A complete graph of labelled edges is neither readable nor quick to lay out beyond a
  // hundred or so edges: then home's edges and the cheapest others, in their order.
  std::vector<char> keep(edges.size(), 1);
  if (edges.size() > max_edges) {
    std::vector<std::size_t> order(edges.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (edges[a].home != edges[b].home) return edges[a].home;
      return edges[a].cost < edges[b].cost;
    });
    for (std::size_t i = max_edges; i < order.size(); ++i) keep[order[i]] = 0;
  }
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (keep[i] != 0) o += edges[i].line;
  if (edges.size() > max_edges) {
    if (dropped != nullptr) *dropped = edges.size() - max_edges;
    o += "  cut [shape=note, label=" +
         dot_quote(std::to_string(max_edges) + " of " + std::to_string(edges.size()) +
                   " position pairs drawn: home's and the cheapest; " + scene.name +
                   ".costmap.dot and .costmap.json hold all") +
         "];\n";
  }
  return o + "}\n";
}

std::string costmap_report(const Costmap& cm, const Scene& scene, const CostmapStats* stats) {
  std::string o;
  char buf[256];
  const std::uint32_t E = cm.endpoints();
  o += std::string("costmap (") + algorithm_name(cm.algorithm) + "; edges are k-nearest candidates, checked lazily): " + std::to_string(cm.num_positions) +
       " positions (" + std::to_string(cm.num_locations) + " locations), " + std::to_string(cm.num_grasps) +
       " grasps, " + std::to_string(cm.roadmaps.size()) + " roadmaps, " + std::to_string(cm.paths.size()) +
       " witness paths\n";
  for (std::size_t r = 0; r < cm.roadmaps.size(); ++r) {
    const auto& ri = cm.roadmaps[r];
    std::size_t rules = 0, conditional = 0, finite = 0;
    for (std::uint32_t a = 0; a < E; ++a)
      for (std::uint32_t b = 0; b < E; ++b) {
        if (a == b || (r * E + a) * E + b >= cm.rules.size()) continue;
        const auto& rs = cm.at(r, a, b);
        finite += rs.empty() ? 0 : 1;
        rules += rs.size();
        for (const auto& x : rs) conditional += x.cond.empty() ? 0 : 1;
      }
    std::snprintf(buf, sizeof buf,
                  "  roadmap %-24s %7zu milestones %8zu edges %10zu collision checks %8.3f s  "
                  "%zu pairs with a path, %zu rules (%zu conditional)\n",
                  ri.name.c_str(), ri.milestones, ri.edges, ri.collision_checks, ri.seconds, finite, rules, conditional);
    o += buf;
    if (stats && r < stats->roadmaps.size()) {
      const auto& s = stats->roadmaps[r];
      std::snprintf(buf, sizeof buf,
                    "    %zu pairs planned, %zu searches in %zu rounds; edges checked lazily: %zu (%zu valid), "
                    "witness edges re-checked: %zu\n",
                    s.pairs, s.searches, s.rounds, s.edges_checked, s.edges_valid, s.edges_rechecked);
      o += buf;
      if (!s.unreachable.empty()) {
        o += "    unreachable:";
        for (std::size_t i = 0; i < s.unreachable.size(); ++i) { o += (i ? ", " : " "); o += s.unreachable[i]; }
        o += "\n";
      }
      if (s.dropped) o += "    " + std::to_string(s.dropped) + " rule(s) dropped by the witness re-check\n";
      if (s.truncated) o += "    " + std::to_string(s.truncated) + " pair(s) truncated (Algorithm 3 cap)\n";
    } else {
      // Without stats: endpoints with a configuration but no path in this roadmap.
      std::string lost;
      for (std::uint32_t e = 0; e < E; ++e) {
        const bool has_config = e == 0 ? ri.shape < 0
                                       : (cm.pregrasp.size() > e - 1 && cm.pregrasp[e - 1].has_value() &&
                                          (ri.grasp < 0 || static_cast<int>((e - 1) % cm.num_grasps) == ri.grasp));
        if (!has_config) continue;
        bool linked = false;
        for (std::uint32_t b = 0; b < E && !linked; ++b) linked = b != e && !cm.at(r, e, b).empty();
        if (!linked) {
          lost += lost.empty() ? " " : ", ";
          lost += endpoint_name(cm, &scene, e);
        }
      }
      if (!lost.empty()) o += "    unreachable:" + lost + "\n";
    }
  }
  std::string missing;
  for (std::uint32_t p = 0; p < cm.num_positions; ++p)
    for (std::uint32_t g = 0; g < cm.num_grasps; ++g) {
      const std::size_t k = static_cast<std::size_t>(p) * cm.num_grasps + g;
      if (k < cm.pregrasp.size() && !cm.pregrasp[k]) {
        missing += missing.empty() ? " " : ", ";
        missing += position_name(cm, &scene, p) + ":" + grasp_name(&scene, g);
      }
    }
  if (!missing.empty()) o += "  no pre-grasp configuration:" + missing + "\n";
  if (stats) {
    std::snprintf(buf, sizeof buf, "  costmap stage: %.3f s\n", stats->seconds);
    o += buf;
  }
  return o;
}

std::string costmap_report(const Costmap& cm) {
  Scene none;
  // Names fall back to indices ("location#3", "grasp#1") without a scene.
  std::string o = costmap_report(cm, none, nullptr);
  return o;
}

}  // namespace rsc
