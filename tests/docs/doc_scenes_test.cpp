// Every scene in the documentation is a file that compiles. A ```yaml block of docs/*.md
// (or README.md) whose text has a top-level `rscene:` key is a scene; the line before the
// block must be `<!-- scene: PATH -->` naming a file of the repository, the block must equal
// that file byte for byte, and the file must compile to a winning strategy. So an example
// in the docs cannot drift from the file or stop working unnoticed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/driver/pipeline.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = RSC_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct DocScene {
  std::string doc;     // e.g. docs/rscene.md
  int line = 0;        // 1-based line of the opening fence
  std::string marker;  // PATH of `<!-- scene: PATH -->`, empty when missing
  std::string text;    // the block's text
};

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool is_scene(const std::string& block) {
  for (const std::string& l : lines_of(block))
    if (l.rfind("rscene:", 0) == 0) return true;
  return false;
}

std::vector<DocScene> doc_scenes(const fs::path& doc, const std::string& rel) {
  std::vector<DocScene> out;
  const std::vector<std::string> lines = lines_of(slurp(doc));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("```", 0) != 0 || lines[i].size() == 3) continue;  // an opening fence has a language
    std::size_t j = i + 1;
    std::string text;
    while (j < lines.size() && lines[j].rfind("```", 0) != 0) text += lines[j++] + "\n";
    if (is_scene(text)) {
      DocScene d{rel, static_cast<int>(i + 1), "", text};
      const std::string prefix = "<!-- scene: ";
      if (i > 0 && lines[i - 1].rfind(prefix, 0) == 0 && lines[i - 1].size() > prefix.size() + 4 &&
          lines[i - 1].compare(lines[i - 1].size() - 4, 4, " -->") == 0)
        d.marker = lines[i - 1].substr(prefix.size(), lines[i - 1].size() - prefix.size() - 4);
      out.push_back(std::move(d));
    }
    i = j;
  }
  return out;
}

std::vector<DocScene> all_doc_scenes() {
  std::vector<fs::path> docs{kRoot / "README.md"};
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  std::sort(docs.begin(), docs.end());
  std::vector<DocScene> out;
  for (const fs::path& d : docs) {
    auto s = doc_scenes(d, fs::relative(d, kRoot).string());
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

TEST(DocScenes, FinderSeesScenesAndOnlyScenes) {
  // The finder itself: a scene block with its marker, a non-scene block, a scene without one.
  const fs::path tmp = fs::temp_directory_path() / ("rsc_doc_scenes_" + std::to_string(::getpid()) + ".md");
  {
    std::ofstream f(tmp);
    f << "text\n<!-- scene: examples/a.rscene -->\n```yaml\n# c\nrscene: 1\n```\n```yaml\nplanner: {}\n```\n"
         "```yaml\nrscene: 1\nname: b\n```\n";
  }
  const auto s = doc_scenes(tmp, "t.md");
  fs::remove(tmp);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].marker, "examples/a.rscene");
  EXPECT_EQ(s[0].text, "# c\nrscene: 1\n");
  EXPECT_EQ(s[0].line, 3);
  EXPECT_EQ(s[1].marker, "");
  EXPECT_EQ(s[1].text, "rscene: 1\nname: b\n");
}

TEST(DocScenes, EveryDocSceneIsARepositoryFileThatCompiles) {
  const std::vector<DocScene> scenes = all_doc_scenes();
  ASSERT_FALSE(scenes.empty()) << "docs/rscene.md shows a complete example";
  for (const DocScene& d : scenes) {
    SCOPED_TRACE(d.doc + ":" + std::to_string(d.line));
    ASSERT_FALSE(d.marker.empty()) << "a scene block needs `<!-- scene: PATH -->` on the line before it";
    const fs::path file = kRoot / d.marker;
    ASSERT_TRUE(fs::is_regular_file(file)) << d.marker << " does not exist";
    EXPECT_EQ(d.text, slurp(file)) << "the block differs from " << d.marker;

    rsc::CompileOptions opts;
    opts.threads = 2;
    opts.svg = false;
    rsc::Diagnostics diags;
    rsc::SourceMap sources;
    std::unique_ptr<rsc::Compiled> c = rsc::compile_in_memory(file.string(), opts, diags, sources);
    diags.sort();
    EXPECT_EQ(c->status, rsc::CompileResult::Status::Ok) << diags.render(sources);
    ASSERT_TRUE(c->solution.has_value());
    EXPECT_TRUE(c->solution->winning);
    EXPECT_EQ(diags.error_count(), 0u) << diags.render(sources);
  }
}

}  // namespace
