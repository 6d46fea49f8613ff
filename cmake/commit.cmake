# Writes OUT, a header with the git commit of SOURCE_DIR, for `gannet --version`, the runs'
# case.resolved.toml and `gannet validate`'s report. Run at every build (common/CMakeLists.txt);
# OUT is rewritten only when its text changes, so that only common/version.cpp recompiles after a
# commit. Read-only git commands only.
set(commit "unknown (not a git checkout)")
set(changes false)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${SOURCE_DIR}
    OUTPUT_VARIABLE head RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0)
    set(commit "${head}")
    # --no-optional-locks: do not refresh the index, which others may be using.
    execute_process(COMMAND ${GIT_EXECUTABLE} --no-optional-locks diff --quiet HEAD --
      WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE dirty OUTPUT_QUIET ERROR_QUIET)
    if(dirty EQUAL 1)
      set(changes true)
    endif()
  endif()
endif()
string(CONCAT text "#pragma once\n// Generated at build time by validation/commit.cmake.\n"
  "namespace gannet::build {\n"
  "/// The git commit gannet was built from.\n"
  "inline constexpr const char* kGitCommit = \"${commit}\";\n"
  "/// Whether tracked files differed from that commit when it was built.\n"
  "inline constexpr bool kGitLocalChanges = ${changes};\n"
  "}  // namespace gannet::build\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
