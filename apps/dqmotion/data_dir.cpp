#include "data_dir.hpp"

#include <cstdlib>
#include <fstream>
#include <system_error>

namespace fs = std::filesystem;

namespace dqm::cli {

fs::path selfExe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : p;
}

namespace {

std::vector<fs::path> candidates() {
  std::vector<fs::path> c;
  if (const char* env = std::getenv("DQMOTION_DATA_DIR"); env && *env) c.emplace_back(env);
  const fs::path exe = selfExe();
  if (!exe.empty()) {
    const fs::path bin = exe.parent_path();
    c.push_back(bin.parent_path() / "share" / "dqmotion" / "data");
    std::ifstream list(bin / "dqmotion-data-dirs.txt");
    for (std::string line; std::getline(list, line);)
      if (!line.empty()) c.emplace_back(line);
  }
  return c;
}

}  // namespace

std::vector<fs::path> dataDirs() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const fs::path& p : candidates())
    if (fs::is_directory(p, ec)) out.push_back(p);
  return out;
}

fs::path findData(const fs::path& relative) {
  std::error_code ec;
  for (const fs::path& d : dataDirs())
    if (fs::exists(d / relative, ec)) return d / relative;
  return {};
}

std::string dataDirsSearched() {
  std::string s;
  for (const fs::path& p : candidates()) s += (s.empty() ? "" : ", ") + p.string();
  return s.empty() ? "no data folder ($DQMOTION_DATA_DIR unset, /proc/self/exe unreadable)" : s;
}

}  // namespace dqm::cli
