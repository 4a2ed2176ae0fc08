// dqmotion CLI: input/output clash checks; see paths.hpp.
#include "paths.hpp"

#include <cctype>
#include <iostream>
#include <system_error>

#include <spdlog/spdlog.h>

#include "command.hpp"

namespace dqm::cli {

namespace fs = std::filesystem;

namespace {

/// `-` (standard input) is compared as what standard input is.
fs::path named(const fs::path& p) { return p.native() == "-" ? fs::path("/dev/stdin") : p; }

fs::path realForm(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

CLI::Validator existingInput() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s == "-") return {};
        std::error_code ec;
        const auto st = fs::status(s, ec);  // stat: a FIFO is not opened here
        if (ec || !fs::exists(st)) {
          noteMissingInput();  // exit 2, as when a command's reading finds it (command.hpp)
          return "no such file: " + s;
        }
        if (fs::is_directory(st)) {
          noteMissingInput();
          return "is a folder, not a file: " + s;
        }
        return {};
      },
      "FILE or - (standard input)", "EXISTING_INPUT");
}

bool samePath(const fs::path& a0, const fs::path& b0) {
  if (a0.empty() || b0.empty()) return false;
  const fs::path a = named(a0), b = named(b0);
  std::error_code ea, eb;
  const bool ax = fs::exists(a, ea), bx = fs::exists(b, eb);
  if (ax && bx) {
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);  // st_dev and st_ino
    if (!ec) return same;
  }
  return realForm(a) == realForm(b);
}

bool isInside(const fs::path& p0, const fs::path& dir) {
  if (p0.empty() || dir.empty()) return false;
  const fs::path p = named(p0);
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
    spdlog::error(text("dqmotion ", command, ": ", why));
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

int checkOutputExtension(const std::string& command, const NamedPath& output,
                         const std::vector<std::string>& extensions, const std::string& content) {
  if (output.path.empty()) return kOk;
  std::error_code ec;
  const auto st = fs::status(output.path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) return kOk;  // /dev/null, a FIFO, a pipe
  std::string ext = output.path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& e : extensions)
    if (ext == e) return kOk;
  std::string names;
  for (const auto& e : extensions) names += (names.empty() ? "" : " or ") + e;
  spdlog::error(text("dqmotion ", command, ": ", output.label, " ", output.path.string(), ": writes ", content,
                     "; name it ", names));
  return kUsage;
}

}  // namespace dqm::cli
