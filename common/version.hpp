#pragma once
// What gannet was built from: its version and git commit, for `gannet --version`, the runs'
// case.resolved.toml and `gannet validate`'s report; and where its data files are.

#include <filesystem>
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
/// The folder of gannet's data files (the plot scripts): share/gannet beside the program's bin/,
/// found from the running program (/proc/self/exe), in the build tree (build/bin, build/share)
/// as in an install (PREFIX/bin, PREFIX/share). Not a path fixed at build time: a program copied
/// elsewhere looks beside itself.
std::filesystem::path data_dir();

}  // namespace gannet
