#include "compiler/emit/render.hpp"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <cstdio>
#include <memory>
#include <mutex>

namespace rsc {

namespace {
std::mutex gv_mutex;
// Graphviz reports errors through a callback; collect them per call.
std::string* gv_errors = nullptr;
int collect_error(char* msg) {
  if (gv_errors != nullptr && msg != nullptr) *gv_errors += msg;
  return 0;
}
}  // namespace

std::optional<std::string> render_svg(const std::string& dot, std::string* error) {
  std::lock_guard<std::mutex> lock(gv_mutex);
  std::string errors;
  gv_errors = &errors;
  agseterrf(collect_error);
  agseterr(AGERR);
  struct Cleanup {
    ~Cleanup() { gv_errors = nullptr; }
  } cleanup;

  // One context for the whole process, never freed: Graphviz 2.43 keeps a global text-span
  // cache (pango plugin) that points into the context's memory, so freeing a context and
  // creating another one reads freed memory on the next layout (found by AddressSanitizer).
  static GVC_t* const context = gvContext();
  GVC_t* gvc = context;
  if (gvc == nullptr) {
    if (error) *error = "could not create a Graphviz context";
    return std::nullopt;
  }
  Agraph_t* g = agmemread(dot.c_str());
  if (g == nullptr) {
    if (error) *error = "Graphviz could not parse the DOT text: " + errors;
    return std::nullopt;
  }
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(g, agclose);
  if (gvLayout(gvc, g, "dot") != 0) {
    if (error) *error = "Graphviz layout failed: " + errors;
    return std::nullopt;
  }
  char* data = nullptr;
  unsigned int length = 0;
  int rc = gvRenderData(gvc, g, "svg", &data, &length);
  std::optional<std::string> out;
  if (rc == 0 && data != nullptr) {
    out = std::string(data, length);
  } else if (error) {
    *error = "Graphviz could not render SVG: " + errors;
  }
  if (data != nullptr) gvFreeRenderData(data);
  gvFreeLayout(gvc, g);
  return out;
}

std::string dot_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      default: out += c;
    }
  }
  out += '"';
  return out;
}

}  // namespace rsc
