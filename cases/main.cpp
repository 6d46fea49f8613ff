// The gannet command line. Each subcommand is a pair: setup_<name> declares its options, and
// <name>_command runs it. main dispatches and maps every error to an exit code (docs/design.md).

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/default_case.hpp"
#include "cases/run_size.hpp"
#include "cases/runner.hpp"
#include "common/error.hpp"
#include "postproc/render.hpp"
#include "validation/validate.hpp"

namespace {

using namespace gannet;

constexpr const char* kVersion = GANNET_VERSION;  // project(VERSION) in CMakeLists.txt

/// An integer >= 1, with a message that says so (CLI11's PositiveNumber prints its range as
/// 0 to 1.8e308 in full, 300 digits).
const CLI::Validator kAtLeastOne(
    [](std::string& text) -> std::string {
      std::size_t end = 0;
      long value = 0;
      try {
        value = std::stol(text, &end);
      } catch (const std::exception&) {
        end = 0;
      }
      if (end != text.size() || value < 1) return "must be an integer >= 1, not '" + text + "'";
      return "";
    },
    "INTEGER >= 1");

// ---------------------------------------------------------------------------------------------
// gannet run [CASE.toml] [--set PATH=VALUE]... [--out DIR] [--allow-large] | gannet run --resume
// DIR

struct RunOptions {
  std::string case_file;               // empty: the built-in default case
  std::vector<std::string> overrides;  // "PATH=VALUE", applied in order
  std::string out_dir = "out";
  std::string resume_dir;     // --resume DIR: go on from its last checkpoint
  bool allow_large = false;   // run what the size check refuses
  cases::RunControl control;  // the tests' stops (hidden options)
};

CLI::App* setup_run(CLI::App& app, RunOptions& opt) {
  CLI::App* run = app.add_subcommand("run", "Run a case (the built-in default case without CASE)");
  CLI::Option* case_file =
      run->add_option("case", opt.case_file,
                      fmt::format("The case file (TOML). Without one, the built-in {}: the "
                                  "hemispherical bird at 100 m/s on the rigid leading edge "
                                  "(Cerquaglia et al. 2017, sec. 5)",
                                  cases::kDefaultCaseName))
          ->type_name("CASE.toml");
  CLI::Option* set =
      run->add_option(
             "--set", opt.overrides,
             "Override a value of the case, before it is checked. PATH is dotted; an array "
             "of tables is addressed by its name (body.jet.velocity). VALUE is TOML: a "
             "number, an array, true/false or a quoted string. Repeatable")
          ->type_name("PATH=VALUE")
          ->allow_extra_args(false);
  CLI::Option* out = run->add_option("--out", opt.out_dir,
                                     "The output folder, created if needed. The run owns it: the "
                                     "files an earlier run wrote there are removed")
                         ->type_name("DIR")
                         ->capture_default_str();
  run->add_option("--resume", opt.resume_dir,
                  "Go on with the run in DIR from its last checkpoint, appending to its outputs, "
                  "with the case it ran (DIR/case.resolved.toml)")
      ->type_name("DIR")
      ->excludes(out)
      ->excludes(case_file)
      ->excludes(set);
  run->add_flag("--allow-large", opt.allow_large,
                "Run a case that the size check refuses: more memory than the machine has, more "
                "than 10^7 time steps or 10^6 frames");
  // For the tests of checkpoints: stop after step N as SIGTERM does, or end by SIGKILL.
  run->add_option("--stop-after", opt.control.stop_after_step)->group("");
  run->add_option("--kill-after", opt.control.kill_after_step)->group("");
  run->footer(
      "Exit codes:\n"
      "  0    success (also: --resume of a run that is complete)\n"
      "  1    an internal error: a bug\n"
      "  2    bad input: the message names the file, line and key; nothing is run\n"
      "  3    numerical failure that a smaller time step did not cure; the last good state is "
      "written\n"
      "  4    the environment failed: a full disk, a missing program, no memory\n"
      "  130  stopped by SIGINT, 143 by SIGTERM: a checkpoint of the last step is written; go on "
      "with --resume\n"
      "\n"
      "Examples:\n"
      "  gannet run\n"
      "  gannet run cases/jet_plate.toml --set 'body.jet.velocity=[0,-100]' --set time.end=0.002\n"
      "  gannet run case.toml --set 'fluid.wall_condition=\"free_slip\"' --out results/\n"
      "  gannet run --resume results/");
  return run;
}

/// Creates `dir` and checks that a file can be written in it. Throws InputError.
void check_out_dir(const std::filesystem::path& dir) {
  const SourceLocation where{"--out " + dir.string(), 0};
  const std::string fix = "Choose a folder that you can write, with --out DIR";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(where, "",
                     fmt::format("cannot create the output folder '{}': {}", dir.string(),
                                 ec ? ec.message() : "a file of that name exists"),
                     fix);
  const std::filesystem::path probe = dir / ".gannet_write_test";
  std::ofstream(probe) << "gannet\n";
  const bool written = std::filesystem::file_size(probe, ec) > 0 && !ec;
  std::filesystem::remove(probe, ec);
  if (!written)
    throw InputError(where, "", fmt::format("cannot write in the output folder '{}'", dir.string()),
                     fix);
}

int run_command(const RunOptions& opt) {
  if (!opt.resume_dir.empty()) return cases::resume_run(opt.resume_dir, opt.control);
  const cases::CaseDef def = cases::resolve_case(
      opt.case_file.empty()
          ? cases::read_case_string(cases::kDefaultCaseText,
                                    fmt::format("<default case {}>", cases::kDefaultCaseName),
                                    opt.overrides)
          : cases::read_case_file(opt.case_file, opt.overrides));
  cases::check_run_size(def, opt.allow_large);
  return cases::run_case(def, opt.out_dir, opt.control);
}

// ---------------------------------------------------------------------------------------------
// gannet render RUN_DIR [--field pressure|velocity|fragment] [--every N]

struct RenderCliOptions {
  std::string run_dir;
  std::string field = "pressure";
  std::size_t every = 1;
};

CLI::App* setup_render(CLI::App& app, RenderCliOptions& opt) {
  CLI::App* render = app.add_subcommand(
      "render", "Render the frames of a run as PNGs in RUN_DIR/render/, and an animation of them");
  render->add_option("run_dir", opt.run_dir, "The output folder of a run (its --out DIR)")
      ->type_name("RUN_DIR")
      ->required();
  render
      ->add_option("--field", opt.field,
                   "The colouring of the fluid: pressure (Pa), velocity (magnitude, m/s) or "
                   "fragment (id)")
      ->check(CLI::IsMember({"pressure", "velocity", "fragment"}))
      ->capture_default_str();
  render->add_option("--every", opt.every, "Render every N-th frame of fluid.pvd")
      ->type_name("N")
      ->check(kAtLeastOne)
      ->capture_default_str();
  render->footer(
      "Writes RUN_DIR/render/frame_00000.png, ... (1280x720), view.json (the world-to-pixel "
      "map), and animation.mp4 when ffmpeg is installed (else animation.gif with ImageMagick).\n"
      "Without DISPLAY it starts a private Xvfb (apt-get install xvfb xauth).\n"
      "\n"
      "Exit codes:\n"
      "  0  success\n"
      "  2  bad input: RUN_DIR or its fluid.pvd is missing\n"
      "\n"
      "Examples:\n"
      "  gannet run --out out && gannet render out\n"
      "  gannet render out --field velocity --every 2");
  return render;
}

int render_command(const RenderCliOptions& opt) {
  postproc::RenderOptions ro;
  ro.run_dir = opt.run_dir;
  ro.field = postproc::parse_render_field(opt.field);
  ro.every = opt.every;
  const postproc::RenderResult r = postproc::render_run(ro);
  std::cerr << fmt::format("gannet: {} frame(s) in {}{}\n", r.frames,
                           (std::filesystem::path(opt.run_dir) / "render").string(),
                           r.animation.empty() ? "" : ", animation " + r.animation.string());
  return kExitSuccess;
}

// ---------------------------------------------------------------------------------------------
// gannet validate [STUDY...] [--quick] [--out DIR] [--jobs N]

struct ValidateCliOptions {
  std::vector<std::string> studies;  // empty: all of them
  bool quick = false;
  std::string out_dir = "validation_out";
  unsigned jobs = 0;  // 0: the number of cores
};

CLI::App* setup_validate(CLI::App& app, ValidateCliOptions& opt) {
  CLI::App* validate = app.add_subcommand(
      "validate", "Run the validation studies and write their plots, CSVs and report.md");
  validate
      ->add_option("study", opt.studies,
                   fmt::format("The studies to run: {}. Without any, all of them",
                               fmt::join(validation::study_names(), ", ")))
      ->type_name("STUDY");
  validate->add_flag("--quick", opt.quick,
                     "The reduced set meant for CI: 10 and 100 m/s, convergence with h = L/10 "
                     "and L/20, the profile; no birds or gate unless named");
  validate->add_option("--out", opt.out_dir, "The output folder, created if needed")
      ->type_name("DIR")
      ->capture_default_str();
  validate->add_option("--jobs", opt.jobs, "Runs at a time (default: the number of cores)")
      ->type_name("N")
      ->check(kAtLeastOne);
  validate->footer(
      "Each run is a child `gannet run` of this program, into DIR/runs/<run>/ with its log "
      "there.\nDIR gets report.md (every check, its reference, value, tolerance and PASS/FAIL), "
      "a PNG and its CSV per study, and bookkeeping.png.\n"
      "\n"
      "Exit codes:\n"
      "  0  every check passes\n"
      "  1  a check fails (or an internal error)\n"
      "  2  bad input: an unknown study, an output folder that cannot be written; nothing is run\n"
      "\n"
      "Examples:\n"
      "  gannet validate --quick\n"
      "  gannet validate speed profile --out validation --jobs 2");
  return validate;
}

int validate_command(const ValidateCliOptions& opt, int argc, char** argv) {
  validation::ValidateOptions vo;
  vo.studies = opt.studies;
  vo.quick = opt.quick;
  vo.out_dir = opt.out_dir;
  vo.jobs = opt.jobs;
  for (int i = 0; i < argc; ++i) vo.command += (i ? " " : "") + std::string(i ? argv[i] : "gannet");
  validation::select_studies(vo.studies, vo.quick);  // an unknown study: exit 2 first
  check_out_dir(opt.out_dir);
  return validation::validate(vo);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gannet: PFEM simulation of soft bodies (a bird, modelled as water) striking "
      "aircraft structures, in 2D"};
  app.set_version_flag("--version", fmt::format("gannet {}", kVersion));
  app.require_subcommand(1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format("gannet: error: {}\nRun with --help for more information.\n", e.what());
  });
  RunOptions run_options;
  const CLI::App* run = setup_run(app, run_options);
  RenderCliOptions render_options;
  const CLI::App* render = setup_render(app, render_options);
  ValidateCliOptions validate_options;
  const CLI::App* validate = setup_validate(app, validate_options);

  try {
    // A first word that is neither an option nor a command: name it (CLI11 would only say that
    // a command is required).
    const std::string first = argc > 1 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' && first != "run" && first != "render" &&
        first != "validate") {
      std::cerr << fmt::format(
          "gannet: error: unknown command '{}'; the commands are run, render and validate\n"
          "Run with --help for more information.\n",
          first);
      return kExitBadInput;
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? kExitSuccess : kExitBadInput;  // --help and --version give 0
    }
    if (run->parsed()) return run_command(run_options);
    if (render->parsed()) return render_command(render_options);
    if (validate->parsed()) return validate_command(validate_options, argc, argv);
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "gannet: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const NumericalError& e) {
    std::cerr << "gannet: numerical failure: " << e.what() << "\n";
    return kExitNumerical;
  } catch (const EnvironmentError& e) {
    std::cerr << "gannet: environment: " << e.what() << "\n";
    return kExitEnvironment;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "gannet: environment: " << e.what() << "\n";
    return kExitEnvironment;
  } catch (const std::bad_alloc&) {
    std::cerr << "gannet: environment: out of memory. Free memory on this machine, or make the "
                 "case smaller (a larger fluid.spacing, fewer beam elements)\n";
    return kExitEnvironment;
  } catch (const std::exception& e) {
    std::cerr << "gannet: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
}
