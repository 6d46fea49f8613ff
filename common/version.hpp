#pragma once
// What gannet was built from: its version and git commit, for `gannet --version`, the runs'
// case.resolved.toml and `gannet validate`'s report.

#include <string>

namespace gannet {

/// gannet's version, project(VERSION) in CMakeLists.txt, e.g. "0.1.0".
const char* version();
/// The git commit gannet was built from (40 hex digits), or "unknown (not a git checkout)".
const char* git_commit();
/// Whether tracked files differed from that commit when gannet was built.
bool git_local_changes();
/// "gannet 0.1.0, commit 3253afa8..." and ", with local changes" when git_local_changes().
std::string version_line();

}  // namespace gannet
