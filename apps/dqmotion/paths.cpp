// dqmotion CLI: input/output clash checks; see paths.hpp.
#include "paths.hpp"

#include <iostream>
#include <system_error>

#include "command.hpp"

namespace dqm::cli {

namespace fs = std::filesystem;

namespace {

fs::path realForm(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

bool samePath(const fs::path& a, const fs::path& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ea, eb;
  const bool ax = fs::exists(a, ea), bx = fs::exists(b, eb);
  if (ax && bx) {
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);  // st_dev and st_ino
    if (!ec) return same;
  }
  return realForm(a) == realForm(b);
}

bool isInside(const fs::path& p, const fs::path& dir) {
  if (p.empty() || dir.empty()) return false;
  const fs::path rp = realForm(p), rd = realForm(dir);
  auto d = rd.begin();
  auto q = rp.begin();
  for (; d != rd.end(); ++d, ++q) {
    if (d->empty()) continue;  // a trailing separator
    if (q == rp.end() || *q != *d) return false;
  }
  return true;
}

int checkPaths(const std::string& command, const std::vector<NamedPath>& inputs,
               const std::vector<NamedPath>& outputs) {
  auto refuse = [&](const std::string& why) {
    std::cerr << "dqmotion " << command << ": " << why << "\n";
    return kUsage;
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& o = outputs[i];
    if (o.path.empty()) continue;
    for (const NamedPath& in : inputs)
      if (samePath(o.path, in.path))
        return refuse(
            o.label + " " + o.path.string() + " is the " + in.label + " " + in.path.string() +
            " (the same file): refusing to overwrite an input; choose another output name");
    for (std::size_t j = 0; j < i; ++j)
      if (samePath(o.path, outputs[j].path))
        return refuse(
            o.label + " " + o.path.string() + " and " + outputs[j].label + " " +
            outputs[j].path.string() +
            " are the same file: one output would overwrite the other; give them different names");
  }
  return kOk;
}

}  // namespace dqm::cli
