// dqmotion CLI: where its built-in data (paper tables, the sample landmark recording, the viewer
// page) lives at run time (issue 16 item 1). No path of the source or build tree is compiled in:
//
//   1. $DQMOTION_DATA_DIR, when set (a folder laid out like the repo's data/);
//   2. <exe>/../share/dqmotion/data, <exe> being /proc/self/exe: an installed binary
//      (cmake --install, the Debian package) wherever its prefix was moved;
//   3. the folders listed one per line in <exe's folder>/dqmotion-data-dirs.txt: a binary run from
//      its build tree (CMake writes that file beside the binary and never installs it), first the
//      shared/ folder's data/ when the checkout has one, then the repo's data/.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace dqm::cli {

/// The data folders in the order above (only those that exist).
std::vector<std::filesystem::path> dataDirs();

/// The first `dir / relative` that exists among dataDirs(); empty when none does.
std::filesystem::path findData(const std::filesystem::path& relative);

/// The running executable (/proc/self/exe), empty when it cannot be read.
std::filesystem::path selfExe();

/// One line naming where dataDirs() looked, for messages ("looked in A, B").
std::string dataDirsSearched();

}  // namespace dqm::cli
