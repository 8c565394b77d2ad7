// The oracle of the YAML depth pre-scan (lang/yaml_depth.hpp), shared by its unit test and
// the scene fuzzer: the deepest collection nesting yaml-cpp's own parser reaches in the
// first document (its event stream, independent of the scan). A parse error ends the
// count; the depth reached before it still counts.
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>
#include <string>

namespace rsc::test {

/// Maximum collection nesting of the first YAML document, as yaml-cpp parses it.
class DepthCounter : public YAML::EventHandler {
 public:
  int depth = 0, max_depth = 0;
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    max_depth = std::max(max_depth, ++depth);
  }
  void OnSequenceEnd() override { --depth; }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    max_depth = std::max(max_depth, ++depth);
  }
  void OnMapEnd() override { --depth; }
};

/// The depth yaml-cpp reaches on `text`.
inline int yaml_cpp_depth(const std::string& text) {
  DepthCounter c;
  try {
    std::istringstream in(text);
    YAML::Parser p(in);
    p.HandleNextDocument(c);
  } catch (const YAML::Exception&) {
  }
  return c.max_depth;
}

}  // namespace rsc::test
