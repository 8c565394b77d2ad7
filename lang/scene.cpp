// Queries on a resolved Scene (lang/scene.hpp).
#include "lang/scene.hpp"

#include <algorithm>

namespace rsc {

std::vector<int> Scene::grasps_for(int object) const {
  std::vector<int> out;
  if (object < 0 || static_cast<std::size_t>(object) >= objects.size()) return out;
  const Object& o = objects[static_cast<std::size_t>(object)];
  for (std::size_t g = 0; g < grasps.size(); ++g) {
    const std::vector<std::string>& cls = grasps[g].classes;
    bool applies = cls.empty();
    for (const std::string& c : cls) {
      if (c == o.name || std::binary_search(o.classes.begin(), o.classes.end(), c)) {
        applies = true;
        break;
      }
    }
    if (applies) out.push_back(static_cast<int>(g));
  }
  return out;
}

std::vector<std::string> Scene::classes() const {
  std::vector<std::string> out;
  for (const Object& o : objects) out.insert(out.end(), o.classes.begin(), o.classes.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace rsc
