#include "validation/plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "cases/case_reader.hpp"
#include "cases/scenario.hpp"
#include "common/error.hpp"
#include "validation/build.hpp"
#include "validation/format.hpp"

namespace gannet::validation {

namespace fs = std::filesystem;
using cases::BodyDef;
using cases::CaseDef;
using cases::TargetDef;

const std::vector<std::string>& case_names() {
  static const std::vector<std::string> names{kJetCase,  kHemiCase,       kFlatCase, kGateCase,
                                              kEdgeCase, kEdgeOffsetCase, kDamCase,  kPistonCase};
  return names;
}

const char* case_text(const std::string& name) {
  if (name == kJetCase) return kJetCaseText;
  if (name == kHemiCase) return kBirdHemiCaseText;
  if (name == kGateCase) return kGateCaseText;
  if (name == kEdgeCase) return kEdgeCaseText;
  if (name == kEdgeOffsetCase) return kEdgeOffsetCaseText;
  if (name == kDamCase) return kDamCaseText;
  if (name == kPistonCase) return kPistonCaseText;
  return kBirdFlatCaseText;
}

std::size_t Plan::add(const std::string& name, const std::string& case_name,
                      std::vector<std::string> overrides) {
  Run run;
  run.name = name;
  run.case_name = case_name;
  run.overrides = std::move(overrides);
  run.def = resolve(case_name, run.overrides);
  run.key = cases::to_toml(run.def);
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (runs[i].key == run.key) return i;
  const BodyDef& body = run.def.bodies.front();
  run.u0 = norm(body.velocity);
  if (run.u0 > 0.0) run.direction = (1.0 / run.u0) * body.velocity;
  run.extent = cases::body_extent(body, run.direction);
  run.width = cases::body_extent(body, {-run.direction.y, run.direction.x});
  run.rho = run.def.fluid.density;
  run.center = case_name == kEdgeCase || case_name == kEdgeOffsetCase ? kApexColumn : kCenterColumn;
  switch (run.def.fluid.wall_condition) {
    case fluid::WallCondition::free_slip:
      run.wall_condition = "free_slip";
      break;
    case fluid::WallCondition::no_slip_nodal:
      run.wall_condition = "no_slip_nodal";
      break;
    case fluid::WallCondition::no_slip:
      run.wall_condition = "no_slip";
      break;
  }
  const double h = run.def.fluid.spacing;
  const double steps = run.def.time.end.value() / run.def.time.dt.value();
  // bench/RESULTS.md: the cost of a step grows as N^1.22 with N particles.
  run.weight = std::pow(cases::body_area(body) / (h * h), 1.22) * steps;
  runs.push_back(std::move(run));
  return runs.size() - 1;
}

CaseDef Plan::resolve(const std::string& case_name,
                      const std::vector<std::string>& overrides) const {
  try {
    return cases::resolve_case(cases::read_case_file(case_file(case_name), overrides));
  } catch (const InputError& e) {
    throw std::logic_error(
        fmt::format("validate's own run of {} is not valid: {}", case_name, e.what()));
  }
}

namespace {

/// The gap between a body and the nearest rigid plate, m.
double gap_of(const CaseDef& def) {
  double gap = std::numeric_limits<double>::infinity();
  for (const TargetDef& t : def.targets)
    if (t.type == "rigid_plate") {
      const structure::Outline plate = cases::target_outline(t);
      gap = std::min(gap, cases::body_segment_distance(def.bodies.front(), plate.a(0), plate.b(0)));
    }
  return std::isfinite(gap) ? gap : 0.0;
}

}  // namespace

std::size_t add_jet(Plan& plan, const JetSpec& spec) {
  const double u0 = spec.u0;
  const CaseDef base = plan.resolve(kJetCase, {});
  const BodyDef& jet = base.bodies.front();
  const double L = jet.size.x, h0 = base.fluid.spacing;
  const double h = L / spec.l_over_h;
  const double H = spec.long_jet ? kLongJetHeight : jet.size.y;
  std::vector<std::string> o{fmt::format("body.{}.velocity=[0,{}]", jet.name, num(-u0))};
  if (std::abs(h - h0) > 1e-9 * h0) o.push_back(fmt::format("fluid.spacing={}", num(h)));
  if (spec.long_jet) o.push_back(fmt::format("body.{}.size=[{},{}]", jet.name, num(L), num(H)));
  // The case's jet starts one spacing above the plate: keep that at every spacing and height.
  const double bottom = jet.center.y - 0.5 * jet.size.y - h0 + h;
  if (std::abs(h - h0) > 1e-9 * h0 || spec.long_jet)
    o.push_back(
        fmt::format("body.{}.center=[{},{}]", jet.name, num(jet.center.x), num(bottom + 0.5 * H)));
  if (spec.dt) o.push_back(fmt::format("time.dt={}", num(*spec.dt)));
  if (spec.wall_condition)
    o.push_back(fmt::format("fluid.wall_condition=\"{}\"", *spec.wall_condition));
  o.push_back("output.vtk_interval=0");

  const CaseDef def = plan.resolve(kJetCase, o);
  const double step = def.time.dt.value();
  const double t_half = gap_of(def) / u0 + 0.5 * H / u0;
  std::vector<double> times;
  for (int k = -3; k <= 1; ++k)
    if (t_half + k * step > 0.0) times.push_back(t_half + k * step);
  std::string list;
  for (double t : times) append(list, ",", num(t));
  o.push_back(fmt::format("probe.{}.times=[{}]", kWallProbe, list));

  std::string name =
      fmt::format("{}_u{:g}_L{}", spec.long_jet ? "long_jet" : "jet", u0, spec.l_over_h);
  if (spec.dt) name += fmt::format("_dt{:.4g}us", *spec.dt * 1e6);
  if (spec.wall_condition) name += "_" + *spec.wall_condition;
  const std::size_t i = plan.add(name, kJetCase, o);
  if (plan.runs[i].profile_times.empty()) plan.runs[i].profile_times = times;
  return i;
}

std::size_t add_case(Plan& plan, const std::string& case_name,
                     const std::vector<std::string>& overrides, const std::string& suffix) {
  std::vector<std::string> o;
  if (std::none_of(overrides.begin(), overrides.end(),
                   [](const std::string& s) { return s.rfind("output.vtk_interval=", 0) == 0; }))
    o.push_back("output.vtk_interval=0");
  o.insert(o.end(), overrides.begin(), overrides.end());
  return plan.add(case_name + suffix, case_name, o);
}

std::vector<std::string> mirror_overrides(const CaseDef& def) {
  const auto mirrored = [](Vec2 v) {
    return fmt::format("[{},{}]", v.x == 0.0 ? "0" : num(-v.x), num(v.y));
  };
  std::vector<std::string> o;
  for (const BodyDef& b : def.bodies) {
    if (b.shape == "rectangle") {
      o.push_back(fmt::format("body.{}.center={}", b.name, mirrored(b.center)));
    } else {
      o.push_back(fmt::format("body.{}.tip={}", b.name, mirrored(b.tip)));
      o.push_back(fmt::format("body.{}.direction={}", b.name, mirrored(b.direction)));
    }
    o.push_back(fmt::format("body.{}.velocity={}", b.name, mirrored(b.velocity)));
  }
  return o;
}

void read_back(Run& run, const fs::path& out_dir) {
  const std::string log = fs::relative(run.log, out_dir).string();
  if (!run.result.ok()) {
    run.problem = fmt::format("run {} failed: {}, see {}", run.name, run.result.describe(), log);
    return;
  }
  try {
    run.history = read_table(run.dir / "history.csv");
    const Table& h = *run.history;
    if (run.case_name == kGateCase) {
      // The dam break starts at rest at t = 0: no contact to find, t0 = 0.
      for (const char* c : {"t", "area", "kinetic_energy", kGateTipX, kGateTipY, kCouplingColumn})
        (void)h.column(c);
      run.t0 = 0.0;
      return;
    }
    if (run.case_name == kDamCase) {
      for (const char* c : {"t", "area", "kinetic_energy", kDamFrontX}) (void)h.column(c);
      run.t0 = 0.0;
      return;
    }
    for (const char* c : {"t", "area", "kinetic_energy"}) (void)h.column(c);
    run.t0 = first_nonzero_time(h.column("t"), h.column(run.center));
    if (!run.t0)
      run.problem = fmt::format("run {}: {} is zero throughout, no contact", run.name, run.center);
  } catch (const std::exception& e) {
    run.history.reset();
    run.problem = fmt::format("run {}: {}", run.name, e.what());
  }
}

bool usable(const Run& r) {
  return r.history && r.t0;
}

double mean_ratio(const Run& r, double a, double b) {
  const Table& h = *r.history;
  const double T = r.duration();
  return time_mean(h.column("t"), h.column(r.center), *r.t0 + a * T, *r.t0 + b * T) / r.p_ref();
}

}  // namespace gannet::validation
