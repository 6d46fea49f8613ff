// The gannet command line (cli.hpp). Each subcommand is a pair: setup_<name> declares its
// options, and <name>_command runs it. cli::main dispatches and maps every error to an exit code
// (docs/design.md).

#include "cli/cli.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cases/case_reader.hpp"
#include "cases/default_case.hpp"
#include "cases/run_size.hpp"
#include "cases/runner.hpp"
#include "cases/sweep.hpp"
#include "common/error.hpp"
#include "common/version.hpp"
#include "postproc/render.hpp"
#include "validation/validate.hpp"

namespace {

using namespace gannet;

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
  std::vector<double> range;  // empty: the robust default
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
  render
      ->add_option("--range", opt.range,
                   "The colour range, in Pa or m/s (default: pressure +-P, P the 99th percentile "
                   "of |p| rounded up; speed 0 to its 99th percentile rounded up)")
      ->type_name("LO,HI")
      ->delimiter(',')
      ->expected(2);
  render->footer(
      "Writes RUN_DIR/render/frame_00000.png, ... (720 px high, as wide as the view needs), "
      "view.json (the world-to-pixel map), and animation.mp4 when ffmpeg is installed (else "
      "animation.gif with ImageMagick).\n"
      "Without DISPLAY it starts a private Xvfb (apt-get install xvfb xauth).\n"
      "\n"
      "Exit codes:\n"
      "  0  success\n"
      "  2  bad input: RUN_DIR or its fluid.pvd is missing\n"
      "\n"
      "Examples:\n"
      "  gannet run --out out && gannet render out\n"
      "  gannet render out --field velocity --every 2\n"
      "  gannet render out --range -2e6,2e6");
  return render;
}

int render_command(const RenderCliOptions& opt) {
  postproc::RenderOptions ro;
  ro.run_dir = opt.run_dir;
  ro.field = postproc::parse_render_field(opt.field);
  ro.every = opt.every;
  if (!opt.range.empty()) ro.range = std::array<double, 2>{opt.range[0], opt.range[1]};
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

// ---------------------------------------------------------------------------------------------
// gannet sweep [CASE.toml | DIR] [--set PATH=VALUE]... [--vary PATH=V1,V2,...]... [--jobs N]
//              [--out DIR] [--slurm] [--task K] [--gather]

struct SweepCliOptions {
  std::string source;  // a case file (a new sweep, with --vary), or a sweep's folder
  std::vector<std::string> overrides, vary;
  std::string out_dir;
  unsigned jobs = 0;  // 0: the number of cores
  bool slurm = false, gather = false;
  std::optional<std::size_t> task;
};

CLI::App* setup_sweep(CLI::App& app, SweepCliOptions& opt) {
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a parameter study: every combination of the --vary values, one run each");
  sweep
      ->add_option("source", opt.source,
                   "With --vary: the case file (the built-in default case without one). "
                   "Without: the folder of a sweep, to resume, run one --task or --gather")
      ->type_name("CASE.toml|DIR");
  sweep->add_option("--set", opt.overrides, "Override a value of the case for every point")
      ->type_name("PATH=VALUE")
      ->allow_extra_args(false);
  sweep
      ->add_option("--vary", opt.vary,
                   "A value to vary and its values, TOML each, split at the commas outside "
                   "brackets: --vary 'body.bird.velocity=[0,-50],[0,-100]'. Repeatable: the "
                   "points are every combination")
      ->type_name("PATH=V1,V2,...")
      ->allow_extra_args(false);
  sweep->add_option("--out", opt.out_dir, "The sweep's folder, created if needed (with --vary)")
      ->type_name("DIR");
  sweep->add_option("--jobs", opt.jobs, "Points at a time (default: the number of cores)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--slurm", opt.slurm,
                  "Write DIR/slurm/ (a job array of one task per point, and the gather after "
                  "it) instead of running");
  sweep->add_option("--task", opt.task, "Run point K (0-based: $SLURM_ARRAY_TASK_ID) of DIR")
      ->type_name("K");
  sweep->add_flag("--gather", opt.gather, "Write DIR/sweep.csv from the points run so far");
  sweep->footer(
      "Each point is `gannet run CASE --set ... --out DIR/<point>`, its log in "
      "DIR/<point>/log.txt. DIR/sweep.csv has one row per point: its values, its status and exit "
      "code, the peak and plateau pressure at each probe, the impulse on each target, the final "
      "fragments, the momentum balance and the wall time (docs/sweeps.md).\n"
      "\n"
      "Exit codes:\n"
      "  0  every point ran and exited 0\n"
      "  1  a point failed or has not run (sweep.csv says which); with --task, the run's code\n"
      "  2  bad input: a wrong --vary or --set, a folder that holds another sweep; nothing is run\n"
      "\n"
      "Examples:\n"
      "  gannet sweep cases/bird_plate_hemi.toml --vary 'body.bird.velocity=[0,-50],[0,-100]' "
      "--jobs 2 --out speeds\n"
      "  gannet sweep speeds                    resume: runs the failed and missing points\n"
      "  gannet sweep CASE --vary ... --out DIR --slurm && DIR/slurm/submit.sh\n"
      "  gannet sweep DIR --task 3              one point, as a Slurm array task does");
  return sweep;
}

int sweep_command(const SweepCliOptions& opt) {
  cases::SweepRunOptions ro;
  ro.jobs = opt.jobs ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  const SourceLocation where{"gannet sweep", 0};
  std::filesystem::path dir;
  if (!opt.vary.empty()) {
    if (opt.out_dir.empty())
      throw InputError(where, "", "a new sweep needs --out DIR", "Add --out DIR");
    if (opt.task || opt.gather)
      throw InputError(where, "", "--task and --gather take a sweep's folder, not --vary",
                       "Run gannet sweep DIR --task K or gannet sweep DIR --gather");
    dir = opt.out_dir;
    cases::create_sweep(dir, {opt.source, opt.overrides, opt.vary});
  } else {
    if (opt.source.empty() || !opt.overrides.empty() || !opt.out_dir.empty())
      throw InputError(where, "", "give a case and --vary for a new sweep, or the folder of one",
                       "gannet sweep CASE --vary PATH=V1,V2,... --out DIR, or gannet sweep DIR");
    dir = opt.source;
  }
  const cases::Sweep sweep = cases::read_sweep(dir);
  if (opt.slurm) {
    const auto submit =
        cases::write_slurm(dir, sweep, std::filesystem::canonical("/proc/self/exe"), opt.jobs);
    std::cerr << fmt::format("gannet sweep: {} points; submit them with {}\n", sweep.points.size(),
                             submit.string());
    return kExitSuccess;
  }
  if (opt.task) return cases::run_sweep_task(dir, *opt.task, ro);
  if (opt.gather) {
    const cases::SweepTally t = cases::gather_sweep(dir);
    std::cerr << fmt::format("gannet sweep: {} done, {} failed, {} missing; {}\n", t.done, t.failed,
                             t.missing, (dir / "sweep.csv").string());
    return t.done == sweep.points.size() ? kExitSuccess : kExitFailure;
  }
  return cases::run_sweep(dir, ro);
}

}  // namespace

namespace gannet::cli {

int main(int argc, char** argv) {
  CLI::App app{
      "gannet: PFEM simulation of soft bodies (a bird, modelled as water) striking "
      "aircraft structures, in 2D"};
  app.set_version_flag("--version",
                       version_line() + "\ndata files (the plot scripts): " + data_dir().string());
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
  SweepCliOptions sweep_options;
  const CLI::App* sweep = setup_sweep(app, sweep_options);

  try {
    // A first word that is neither an option nor a command: name it (CLI11 would only say that
    // a command is required).
    const std::string first = argc > 1 ? argv[1] : "";
    if (!first.empty() && first[0] != '-' && first != "run" && first != "render" &&
        first != "validate" && first != "sweep") {
      std::cerr << fmt::format(
          "gannet: error: unknown command '{}'; the commands are run, render, validate and sweep\n"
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
    if (sweep->parsed()) return sweep_command(sweep_options);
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

}  // namespace gannet::cli
