#include "compiler/emit/output.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace rsc {

namespace fs = std::filesystem;

std::string safe_stem(const std::string& name) {
  std::string out;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '-' || c == '.';
    out += ok ? c : '_';
  }
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  if (out.size() > 100) out.resize(100);
  if (out.empty()) out = "scene";
  return out;
}

namespace {

void check_name(const std::string& file) {
  if (file.empty() || file.find('/') != std::string::npos || file == "." || file == "..")
    throw std::invalid_argument("output name must be a plain file name: " + file);
}

}  // namespace

OutputSet::~OutputSet() {
  std::error_code ec;
  for (const File& f : files_)
    if (!f.streamed.empty()) fs::remove(f.streamed, ec);
}

void OutputSet::add(const std::string& file, std::string content) {
  check_name(file);
  files_.push_back({file, std::move(content), {}});
}

std::string OutputSet::tmp_path(const std::string& name) const {
  return (fs::path(dir_) / ("." + name + ".tmp." + std::to_string(::getpid()))).string();
}

bool OutputSet::make_dir(Diagnostics& diags) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    diags.error({dir_, 0, 0}, "cannot create the output directory: " + ec.message(),
                "choose another directory with -o");
    return false;
  }
  return true;
}

bool OutputSet::stream(const std::string& file, const std::function<void(std::ostream&)>& write, Diagnostics& diags) {
  check_name(file);
  if (!make_dir(diags)) return false;
  const std::string tmp = tmp_path(file);
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) write(out);
    out.flush();
    if (!out) {
      diags.error({(fs::path(dir_) / file).string(), 0, 0}, "cannot write the output file",
                  "check free space and permissions");
      out.close();
      fs::remove(tmp, ec);
      return false;
    }
  }
  files_.push_back({file, {}, tmp});
  return true;
}

bool OutputSet::commit(Diagnostics& diags) {
  if (!make_dir(diags)) return false;
  std::error_code ec;
  for (File& f : files_) {
    fs::path final_path = fs::path(dir_) / f.name;
    fs::path tmp = f.streamed.empty() ? fs::path(tmp_path(f.name)) : fs::path(f.streamed);
    if (f.streamed.empty()) {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out.write(f.content.data(), static_cast<std::streamsize>(f.content.size()));
      out.flush();
      if (!out) {
        diags.error({final_path.string(), 0, 0}, "cannot write the output file", "check free space and permissions");
        fs::remove(tmp, ec);
        return false;
      }
    }
    fs::rename(tmp, final_path, ec);
    if (ec) {
      diags.error({final_path.string(), 0, 0}, "cannot rename the output into place: " + ec.message());
      fs::remove(tmp, ec);
      return false;
    }
    f.streamed.clear();  // renamed: nothing to remove
  }
  return true;
}

std::vector<std::string> OutputSet::paths() const {
  std::vector<std::string> out;
  for (const File& f : files_) out.push_back((fs::path(dir_) / f.name).string());
  return out;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return static_cast<bool>(in) || in.eof();
}

}  // namespace rsc
