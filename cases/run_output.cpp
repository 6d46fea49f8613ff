// RunOutput (run_output.hpp): the rows of history.csv and fragments.csv, the VTK frames and
// their .pvd series, the line probes' profiles, and their part of a checkpoint; and the columns
// of history.csv (history_columns, runner.hpp), in the order of the rows.

#include "cases/run_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cases/run_folder.hpp"
#include "cases/runner.hpp"
#include "common/atomic_file.hpp"
#include "postproc/profile.hpp"

namespace gannet::cases {

namespace fs = std::filesystem;

std::vector<std::string> history_columns(const CaseDef& def, const coupling::Simulation& sim) {
  std::vector<std::string> c{"step",
                             "t",
                             "dt",
                             "particles",
                             "elements",
                             "fragments",
                             "area",
                             "kinetic_energy",
                             "picard_iterations"};
  for (const auto& t : sim.targets())
    for (const auto& r : t->report()) c.push_back(t->name() + "." + r.key);
  for (const auto& p : def.probes)
    if (p.type == "point") {
      c.push_back(p.name + ".p");
    } else if (p.type == "front") {
      c.push_back(p.name + ".x"), c.push_back(p.name + ".y");
    }
  c.push_back("penetrations");
  c.push_back("retries");
  c.push_back("coupling_iterations");
  c.push_back("coupling_residual");
  c.push_back("momentum_x"), c.push_back("momentum_y");
  c.push_back("reference_volume");
  if (def.fluid.model == fluid::FluidModel::weakly_compressible) c.push_back("mass");
  return c;
}

namespace {
/// Creates dir (and its parents); a failure is the environment's.
void make_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_write_error(dir, ec.value());
}
}  // namespace

RunOutput::RunOutput(const CaseDef& def, const coupling::Simulation& sim, fs::path dir)
    : def_(def),
      sim_(sim),
      dir_(std::move(dir)),
      history_(history_columns(def, sim)),
      writes_(!dir_.empty()) {
  if (writes_) {
    make_folder(dir_ / "vtk");
    make_folder(dir_ / "profiles");
  }
  resolve_probes();
  next_frame_ = def_.output.vtk_interval;
}

void RunOutput::start() {
  if (!writes_) {
    record(coupling::StepReport{});
    return;
  }
  history_file_.create(dir_ / "history.csv", history_.header_line());
  fragments_file_.create(dir_ / "fragments.csv", "t,id,particles,area,cx,cy,vx,vy\n");
  record(coupling::StepReport{});
  write_frame();
}

void RunOutput::write_state(serial::Writer& out) {
  history_file_.sync();
  fragments_file_.sync();
  out("history_size", history_file_.size()), out("history_hash", history_file_.hash());
  out("fragments_size", fragments_file_.size());
  out("fragments_hash", fragments_file_.hash());
  out("frames", frames_), out("next_frame", next_frame_);
  fluid_series_.write_state(out);
  target_series_.write_state(out);
  out("probes", static_cast<std::uint64_t>(probes_.size()));
  for (const ResolvedProbe& p : probes_) out("next_time", p.next_time);
  tracker_.write_state(out);
  out("penetrations", penetrations_), out("retries", retries_);
  out("linear_fallbacks", linear_fallbacks_);
}

void RunOutput::resume(serial::Reader& in) {
  std::uint64_t history_size = 0, history_hash = 0, fragments_size = 0, fragments_hash = 0;
  in("history_size", history_size), in("history_hash", history_hash);
  in("fragments_size", fragments_size), in("fragments_hash", fragments_hash);
  in("frames", frames_), in("next_frame", next_frame_);
  fluid_series_.read_state(in);
  target_series_.read_state(in);
  std::uint64_t probes = 0;
  in("probes", probes);
  if (probes != probes_.size()) in.fail("the probes differ from the case's");
  for (ResolvedProbe& p : probes_) {
    in("next_time", p.next_time);
    if (p.next_time > p.def->times.size()) in.fail("a line probe's next time is out of range");
  }
  tracker_.read_state(in);
  in("penetrations", penetrations_), in("retries", retries_);
  in("linear_fallbacks", linear_fallbacks_);

  history_file_.resume(dir_ / "history.csv", history_size, history_hash);
  fragments_file_.resume(dir_ / "fragments.csv", fragments_size, fragments_hash);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_ / "vtk", ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t digits = name.find_first_of("0123456789");
    if (digits == std::string::npos || !is_gannet_output(fs::path("vtk") / name)) continue;
    if (std::stol(name.substr(digits)) >= frames_) fs::remove(e.path(), ec);
  }
  for (const ResolvedProbe& p : probes_)
    for (std::size_t k = p.next_time; k < p.def->times.size(); ++k)
      fs::remove(dir_ / "profiles" / postproc::profile_file_name(p.def->name, p.def->times[k]), ec);
  if (fluid_series_.size() > 0) fluid_series_.write(dir_ / "fluid.pvd");
  if (target_series_.size() > 0) target_series_.write(dir_ / "targets.pvd");
}

void RunOutput::record(const coupling::StepReport& r) {
  const auto& fluid = sim_.fluid();
  const double dt = r.dt;
  std::vector<double> row{static_cast<double>(r.step),
                          sim_.time(),
                          dt,
                          static_cast<double>(fluid.particles().size()),
                          static_cast<double>(fluid.mesh().triangles.size()),
                          static_cast<double>(fluid.mesh().fragment_count),
                          fluid.area(),
                          fluid.kinetic_energy(),
                          static_cast<double>(r.fluid.picard_iterations)};
  for (const auto& t : sim_.targets())
    for (const auto& rep : t->report()) row.push_back(rep.value);
  const auto& loads = fluid.wall_loads();
  for (auto& probe : probes_) {
    if (probe.def->type == "point") {
      row.push_back(loads.p[probe.node]);
      continue;
    }
    if (probe.def->type == "front") {
      const Vec2 front = wet_front(probe);
      row.push_back(front.x), row.push_back(front.y);
      continue;
    }
    while (writes_ && probe.next_time < probe.def->times.size() &&
           sim_.time() >= probe.def->times[probe.next_time] - 0.5 * dt)
      write_profile(probe, probe.def->times[probe.next_time++]);
  }
  row.push_back(static_cast<double>(r.penetrations));
  row.push_back(static_cast<double>(r.retries));
  row.push_back(static_cast<double>(r.coupling_iterations));
  row.push_back(r.coupling_residual);
  const Vec2 momentum = fluid.momentum();
  row.push_back(momentum.x), row.push_back(momentum.y);
  row.push_back(fluid.reference_volume());
  if (def_.fluid.model == fluid::FluidModel::weakly_compressible) row.push_back(fluid.mass());
  penetrations_ += r.penetrations;
  retries_ += r.retries;
  linear_fallbacks_ += r.fluid.linear_fallbacks;
  const std::string line = history_.format_row(row);  // refuses a value that is not finite
  if (writes_) history_file_.append(line);
  if (keep_rows_) history_.add_row(row);
}

bool RunOutput::frame_due(const coupling::StepReport& r, bool last) {
  const double interval = def_.output.vtk_interval;
  const bool due = last || (interval > 0.0 && sim_.time() >= next_frame_ - 0.5 * r.dt);
  if (!due || !(interval > 0.0)) return due;
  const double reached = sim_.time() + 0.5 * r.dt;
  if (next_frame_ + interval > next_frame_ && (reached - next_frame_) / interval < 1e6) {
    while (next_frame_ <= reached) next_frame_ += interval;
  } else {  // an interval under the round-off of the time: the next step's frame
    next_frame_ = reached + interval;
  }
  return true;
}

void RunOutput::write_frame() {
  if (!writes_) return;
  const auto& fluid = sim_.fluid();
  const auto& P = fluid.particles();
  const auto& mesh = fluid.mesh();
  const auto& walls = fluid.walls();
  const auto& loads = fluid.wall_loads();
  const std::size_t np = P.size(), nw = walls.size();
  std::vector<double> x(P.x), y(P.y), vx(P.vx), vy(P.vy), p(P.p);
  x.insert(x.end(), walls.x.begin(), walls.x.end());
  y.insert(y.end(), walls.y.begin(), walls.y.end());
  vx.insert(vx.end(), walls.vx.begin(), walls.vx.end());
  vy.insert(vy.end(), walls.vy.begin(), walls.vy.end());
  p.insert(p.end(), loads.p.begin(), loads.p.end());
  // The stable ids of fragments.csv, for the .vtu file.
  const std::vector<int> stable = stable_fragment_ids();
  std::vector<std::uint8_t> free(np + nw, 0);
  std::vector<int> fragment(np + nw, -1);
  std::vector<std::int64_t> id(np + nw, -1);
  for (std::size_t i = 0; i < np; ++i) free[i] = (P.flags[i] & fluid::kFreeSurface) != 0;
  for (std::size_t i = 0; i < np && i < mesh.fragment.size(); ++i)
    if (mesh.fragment[i] >= 0) fragment[i] = stable[static_cast<std::size_t>(mesh.fragment[i])];
  for (std::size_t i = 0; i < np; ++i) id[i] = static_cast<std::int64_t>(P.id[i]);
  std::vector<int> triangles;
  triangles.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.insert(triangles.end(), t.begin(), t.end());

  const std::string fluid_file = fmt::format("vtk/fluid_{:06d}.vtu", frames_);
  postproc::write_fluid_vtu(dir_ / fluid_file, {x, y, vx, vy, p, free, fragment, triangles, id});
  fluid_series_.add(sim_.time(), fluid_file);
  fluid_series_.write(dir_ / "fluid.pvd");

  std::vector<postproc::Polyline> lines;
  for (std::size_t k = 0; k < sim_.targets().size(); ++k) {
    const auto& target = *sim_.targets()[k];
    const auto geometry = target.wall();
    const std::size_t b = sim_.wall_offset(k), e = sim_.wall_offset(k + 1);
    lines.push_back({target.name(),
                     geometry.x,
                     geometry.y,
                     geometry.closed,
                     {loads.fx.begin() + b, loads.fx.begin() + e},
                     {loads.fy.begin() + b, loads.fy.begin() + e}});
  }
  if (!lines.empty()) {
    const std::string targets_file = fmt::format("vtk/targets_{:06d}.vtp", frames_);
    postproc::write_polylines_vtp(dir_ / targets_file, lines);
    target_series_.add(sim_.time(), targets_file);
    target_series_.write(dir_ / "targets.pvd");
  }
  append_fragments(stable);
  ++frames_;
}

void RunOutput::resolve_probes() {
  const auto& walls = sim_.fluid().walls();
  for (const auto& probe : def_.probes) {
    std::size_t k = 0;
    while (k < def_.targets.size() && def_.targets[k].name != probe.target) ++k;
    ResolvedProbe r{&probe};
    r.first = sim_.wall_offset(k), r.last = sim_.wall_offset(k + 1);
    r.closed = sim_.targets()[k]->wall().closed;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = r.first; j < r.last; ++j) {
      const double d = std::hypot(walls.x[j] - probe.at.x, walls.y[j] - probe.at.y);
      if (d < best) best = d, r.node = j;
    }
    probes_.push_back(r);
  }
}

Vec2 RunOutput::wet_front(const ResolvedProbe& probe) const {
  const auto& fluid = sim_.fluid();
  const auto& walls = fluid.walls();
  const auto& in_element = fluid.mesh().in_element;
  const std::size_t np = fluid.particles().size(), n = probe.last - probe.first;
  auto wet = [&](std::size_t j) { return np + j < in_element.size() && in_element[np + j]; };
  auto at = [&](std::size_t j) { return Vec2{walls.x[j], walls.y[j]}; };
  // The neighbour of node j along the target, forward or backward; j itself at an open end.
  auto neighbour = [&](std::size_t j, bool forward) {
    if (forward) return j + 1 < probe.last ? j + 1 : probe.closed ? probe.first : j;
    return j > probe.first ? j - 1 : probe.closed ? probe.last - 1 : j;
  };
  if (!wet(probe.node)) return at(probe.node);
  std::array<std::size_t, 2> end{probe.node, probe.node};
  std::array<double, 2> along{0.0, 0.0};  // arc length from the node to each end, m
  std::size_t nodes = 1;                  // in the run
  for (const bool forward : {true, false}) {
    std::size_t& j = end[forward ? 0 : 1];
    for (std::size_t k = neighbour(j, forward); k != j && wet(k) && nodes < n;
         k = neighbour(j, forward)) {
      along[forward ? 0 : 1] += norm(at(k) - at(j));
      j = k, ++nodes;
    }
  }
  if (probe.closed && nodes == n && n > 1) {  // wet all round: halfway round, forward
    const double half = 0.5 * (along[0] + along[1] + norm(at(end[1]) - at(end[0])));
    std::size_t j = probe.node;
    for (double s = 0.0; s < half;) {
      const std::size_t k = neighbour(j, true);
      s += norm(at(k) - at(j));
      j = k;
    }
    return at(j);
  }
  return at(along[0] >= along[1] ? end[0] : end[1]);
}

void RunOutput::write_profile(const ResolvedProbe& probe, double time) {
  const auto& walls = sim_.fluid().walls();
  const auto& loads = sim_.fluid().wall_loads();
  std::vector<double> s, x, y, p;
  for (std::size_t j = probe.first; j < probe.last; ++j) {
    s.push_back(j == probe.first ? 0.0
                                 : s.back() + std::hypot(walls.x[j] - walls.x[j - 1],
                                                         walls.y[j] - walls.y[j - 1]));
    x.push_back(walls.x[j]), y.push_back(walls.y[j]), p.push_back(loads.p[j]);
  }
  postproc::write_profile_csv(
      dir_ / "profiles" / postproc::profile_file_name(probe.def->name, time), s, x, y, p);
}

std::vector<int> RunOutput::stable_fragment_ids() {
  const auto& P = sim_.fluid().particles();
  const auto& mesh = sim_.fluid().mesh();
  std::vector<int> fragment(P.size(), -1);
  std::copy_n(mesh.fragment.begin(), std::min(P.size(), mesh.fragment.size()), fragment.begin());
  return tracker_.update(P.id, fragment, mesh.fragment_count);
}

void RunOutput::append_fragments(const std::vector<int>& stable) {
  const auto& fluid = sim_.fluid();
  const auto& P = fluid.particles();
  const auto& mesh = fluid.mesh();
  const std::size_t nf = static_cast<std::size_t>(mesh.fragment_count);
  std::vector<double> count(nf, 0), area(nf, 0), cx(nf, 0), cy(nf, 0), vx(nf, 0), vy(nf, 0);
  for (std::size_t i = 0; i < P.size() && i < mesh.fragment.size(); ++i) {
    const int f = mesh.fragment[i];
    if (f < 0) continue;
    count[f] += 1, vx[f] += P.vx[i], vy[f] += P.vy[i];
  }
  const auto& walls = fluid.walls();
  auto X = [&](int n) {
    return mesh.is_wall(n) ? Vec2{walls.x[n - P.size()], walls.y[n - P.size()]}
                           : Vec2{P.x[n], P.y[n]};
  };
  for (const auto& t : mesh.triangles) {
    int f = -1;
    for (int n : t)
      if (!mesh.is_wall(n)) f = mesh.fragment[n];
    const Vec2 a = X(t[0]), b = X(t[1]), c = X(t[2]);
    const double A = fluid::signed_area(a.x, a.y, b.x, b.y, c.x, c.y);
    area[f] += A, cx[f] += A * (a.x + b.x + c.x) / 3.0, cy[f] += A * (a.y + b.y + c.y) / 3.0;
  }
  std::string rows;
  for (std::size_t f = 0; f < nf; ++f)
    rows +=
        fmt::format("{},{},{},{},{},{},{},{}\n", sim_.time(), stable[f], count[f], area[f],
                    area[f] > 0 ? cx[f] / area[f] : 0.0, area[f] > 0 ? cy[f] / area[f] : 0.0,
                    count[f] > 0 ? vx[f] / count[f] : 0.0, count[f] > 0 ? vy[f] / count[f] : 0.0);
  fragments_file_.append(rows);
}

}  // namespace gannet::cases
