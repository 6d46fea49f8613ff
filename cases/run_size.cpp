#include "cases/run_size.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "cases/case_reader.hpp"
#include "cases/target_registry.hpp"
#include "common/error.hpp"

namespace gannet::cases {

namespace {

constexpr double kBase = 35e6;           // bytes: the program, VTK, CGAL, the BLAS
constexpr double kPerNode = 8e3;         // bytes per node, FGMRES and everything else
constexpr double kLuPerNodeRoot = 82.0;  // bytes per node^1.5, UMFPACK's fill
constexpr double kParticleGrowth = 1.3;  // particles added in a splash, at most about
constexpr const char* kAllow = "pass --allow-large to run it anyway";

/// The particles the body's seeding gives (scenario.cpp), without seeding it.
double body_particles(const BodyDef& b, double h) {
  if (b.shape == "rectangle") return (b.size.x / h + 1.0) * (b.size.y / h + 1.0);
  const double perimeter = 2.0 * b.length + 2.0 * b.radius * (b.shape == "bird_hemi" ? 1.6 : 2.0);
  const double area = b.shape == "bird_flat" ? 2.0 * b.radius * b.length
                                             : 2.0 * b.radius * (b.length - b.radius) +
                                                   0.5 * std::numbers::pi * b.radius * b.radius;
  return area / (h * h) + perimeter / h;
}

double perimeter(const structure::Outline& o) {
  double p = 0.0;
  for (std::size_t i = 0; i < o.segments(); ++i) p += norm(o.b(i) - o.a(i));
  return p;
}

std::string bytes(double b) {
  if (b >= 1e12) return fmt::format("{:.3g} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.3g} GB", b / 1e9);
  return fmt::format("{:.3g} MB", b / 1e6);
}

/// A number from /proc/meminfo ("MemAvailable:   23901224 kB"), bytes, or 0.
double meminfo(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key + ":");
  if (at == std::string::npos) return 0.0;
  std::istringstream in(text.substr(at + key.size() + 1));
  double kb = 0.0;
  in >> kb;
  return 1024.0 * kb;
}

double read_number(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return 0.0;
  try {
    return std::stod(word);
  } catch (const std::exception&) {
    return 0.0;
  }
}

}  // namespace

RunSize estimate_run_size(const CaseDef& def) {
  RunSize r;
  const double h = def.fluid.spacing;
  for (const BodyDef& b : def.bodies) r.particles += body_particles(b, h);
  double extra = 0.0;
  for (const TargetDef& t : def.targets) {
    r.wall_nodes += perimeter(target_outline(t)) / h + 1.0;
    const RegisteredTarget* type = find_target_type(t.type);
    if (type && type->memory) {
      const double m = type->memory(t.def);
      extra += m;
      if (m > r.heaviest_memory) r.heaviest = t.name, r.heaviest_memory = m;
    }
  }
  const double dt = def.time.dt.value_or(0.0), end = def.time.end.value_or(0.0);
  r.steps = dt > 0.0 ? end / dt : 0.0;
  r.frames = def.output.vtk_interval > 0.0 ? end / def.output.vtk_interval + 1.0 : 2.0;
  const double nodes = kParticleGrowth * r.particles + r.wall_nodes;
  const bool direct = def.fluid.linear_solver == fluid::LinearSolverKind::umfpack;
  r.memory =
      kBase + kPerNode * nodes + (direct ? kLuPerNodeRoot * nodes * std::sqrt(nodes) : 0.0) + extra;
  return r;
}

MachineMemory machine_memory() {
  std::ifstream in("/proc/meminfo");
  std::ostringstream text;
  text << in.rdbuf();
  MachineMemory m;
  m.total = meminfo(text.str(), "MemTotal");
  m.available = meminfo(text.str(), "MemAvailable");
  // A control group's limit (cgroup v2, then v1) caps what this process may have.
  for (const auto& [limit, usage] :
       {std::pair{"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"},
        std::pair{"/sys/fs/cgroup/memory/memory.limit_in_bytes",
                  "/sys/fs/cgroup/memory/memory.usage_in_bytes"}}) {
    const double cap = read_number(limit);
    if (cap > 0.0 && cap < 1e18) {
      m.total = m.total > 0.0 ? std::min(m.total, cap) : cap;
      const double left = std::max(0.0, cap - read_number(usage));
      m.available = m.available > 0.0 ? std::min(m.available, left) : left;
      break;
    }
  }
  return m;
}

void check_run_size(const CaseDef& def, bool allow_large) {
  if (allow_large) return;
  const RunSize r = estimate_run_size(def);
  const SourceLocation file{def.source, 0};
  if (r.steps > kMaxSteps)
    throw InputError(file, "time.end",
                     fmt::format("is {:.4g} s, {:.3g} time steps of dt = {:.4g} s: more than {:g}",
                                 *def.time.end, r.steps, *def.time.dt, kMaxSteps),
                     fmt::format("Check time.end and time.dt (a typo?), or {}", kAllow));
  if (r.frames > kMaxFrames)
    throw InputError(file, "output.vtk_interval",
                     fmt::format("is {:.4g} s, {:.3g} VTK frames over the end time {:.4g} s: more "
                                 "than {:g}",
                                 def.output.vtk_interval, r.frames, *def.time.end, kMaxFrames),
                     fmt::format("Set a longer vtk_interval (a frame at every step is vtk_interval "
                                 "= dt = {:.4g} s), or {}",
                                 *def.time.dt, kAllow));
  const MachineMemory m = machine_memory();
  if (m.available > 0.0 && r.memory > m.available && r.heaviest_memory > 0.5 * r.memory)
    throw InputError(
        file, "target." + r.heaviest,
        fmt::format("needs about {} of memory (its dense IDA Jacobian), and the run about {}, "
                    "more than the {} available on this machine ({} in all)",
                    bytes(r.heaviest_memory), bytes(r.memory), bytes(m.available), bytes(m.total)),
        fmt::format("Give the beam fewer elements (memory goes as their square), or {}", kAllow));
  if (m.available > 0.0 && r.memory > m.available)
    throw InputError(
        file, "fluid.spacing",
        fmt::format("{} m makes a run of about {:.3g} particles and {:.3g} wall nodes that needs "
                    "about {} of memory{}, more than the {} available on this machine ({} in all)",
                    def.fluid.spacing, r.particles, r.wall_nodes, bytes(r.memory),
                    def.fluid.linear_solver == fluid::LinearSolverKind::umfpack
                        ? " (with UMFPACK's LU)"
                        : "",
                    bytes(m.available), bytes(m.total)),
        fmt::format("Enlarge fluid.spacing (memory goes as 1/h^2), use fewer beam elements, free "
                    "memory, or {}",
                    kAllow));
}

}  // namespace gannet::cases
