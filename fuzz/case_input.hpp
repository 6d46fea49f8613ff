#pragma once
// What the case-reader fuzzer (fuzz/fuzz_case_reader.cpp) does with one input, shared with the
// regression test of the inputs it found (tests/test_case_fuzz_regressions.cpp). The input is
// `--set PATH=VALUE` lines first, then the case file's text. Bad input must be an InputError
// and nothing else: any other exception, or a resolved case that does not read back as itself,
// is a bug, reported by throwing CaseInputBug.

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/run_size.hpp"
#include "cases/runner.hpp"
#include "cases/scenario.hpp"
#include "common/error.hpp"
#include "postproc/history.hpp"

namespace gannet::fuzz {

/// A bug found by an input.
class CaseInputBug : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// The input's overrides (its first lines that start with "--set ") and the rest, its case.
inline std::pair<std::vector<std::string>, std::string> split_input(std::string_view input) {
  std::vector<std::string> overrides;
  while (input.substr(0, 6) == "--set ") {
    const std::size_t end = input.find('\n');
    overrides.emplace_back(input.substr(6, end == std::string_view::npos ? end : end - 6));
    input = end == std::string_view::npos ? std::string_view() : input.substr(end + 1);
  }
  return {overrides, std::string(input)};
}

/// Reads, resolves and size-checks the case; checks that case.resolved.toml reads back as the
/// same case; builds a small case's simulation and its first mesh. Returns true when the case
/// was accepted, false for an InputError; throws CaseInputBug for anything else.
inline bool check_case_input(std::string_view input) {
  const auto [overrides, text] = split_input(input);
  try {
    const cases::CaseDef def =
        cases::resolve_case(cases::read_case_string(text, "<fuzz>", overrides));
    cases::check_run_size(def, false);
    const std::string resolved = cases::to_toml(def);
    const std::string again =
        cases::to_toml(cases::resolve_case(cases::read_case_string(resolved, "<resolved>", {})));
    const auto body = [](const std::string& t) { return t.substr(t.find('\n')); };
    if (body(again) != body(resolved))
      throw CaseInputBug("case.resolved.toml reads back as another case:\n" + resolved +
                         "\n----\n" + again);
    if (cases::estimate_run_size(def).particles <= 3000) {
      // The run's first state: the history's columns (names the CSV can hold) and row 0's
      // values (a speed whose energy is not finite).
      auto sim = cases::build_simulation(def);
      sim->initialize();
      const postproc::History history(cases::history_columns(def, *sim));
      const double energy = sim->fluid().kinetic_energy();
      if (!std::isfinite(energy))
        throw CaseInputBug("the initial kinetic energy is " + std::to_string(energy));
    }
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const CaseInputBug&) {
    throw;
  } catch (const std::exception& e) {
    throw CaseInputBug(std::string("not an InputError: ") + e.what());
  }
}

}  // namespace gannet::fuzz
