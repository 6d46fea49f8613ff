// libFuzzer target: the case reader and --set (fuzz/case_input.hpp). Built by scripts/fuzz with
// clang, -fsanitize=fuzzer,address,undefined; a crash, a sanitizer report or a CaseInputBug is a
// finding, written to build-fuzz/crashes/.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz/case_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;  // a case file is a few kB
  try {
    gannet::fuzz::check_case_input(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const gannet::fuzz::CaseInputBug& e) {
    std::fprintf(stderr, "CaseInputBug: %s\n", e.what());
    std::abort();
  }
  return 0;
}
