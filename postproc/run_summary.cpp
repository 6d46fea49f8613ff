#include "postproc/run_summary.hpp"

#include <cmath>
#include <stdexcept>

namespace gannet::postproc {

RunSummary summarize_run(const Table& history, const SummaryInputs& in) {
  if (history.rows() == 0) throw std::invalid_argument(history.source + ": no rows to summarize");
  const auto& t = history.column("t");
  RunSummary s;
  s.speed = in.speed;
  s.end_time = t.back();
  s.steps = history.column("step").back();
  s.fragments = history.column("fragments").back();
  const double T = in.speed > 0.0 ? in.extent / in.speed : 0.0;
  for (const std::string& name : in.probes) {
    const auto& p = history.column(name + ".p");
    ProbeSummary probe{name};
    const Peak peak = find_peak(t, p);
    probe.peak_p = peak.value, probe.peak_t = peak.t;
    if (const auto t0 = first_nonzero_time(t, p)) {
      probe.first_contact_t = *t0;
      const double a = *t0 + in.plateau_from * T, b = *t0 + in.plateau_to * T;
      if (T > 0.0 && b <= t.back()) probe.plateau_p = time_mean(t, p, a, b);
    }
    s.probes.push_back(probe);
  }
  double along = 0.0;  // the targets' impulse along the direction of motion, N s/m
  for (const std::string& name : in.targets) {
    TargetSummary target{name};
    target.impulse_x = step_integral(t, history.column(name + ".fx"));
    target.impulse_y = step_integral(t, history.column(name + ".fy"));
    along += target.impulse_x * in.direction.x + target.impulse_y * in.direction.y;
    s.targets.push_back(target);
  }
  const double p0 = in.density * history.column("area").front() * in.speed;  // N s/m
  if (p0 > 0.0) {
    const double left = history.column("momentum_x").back() * in.direction.x +
                        history.column("momentum_y").back() * in.direction.y;
    s.momentum_balance = (along + left) / p0;
  }
  return s;
}

std::vector<std::pair<std::string, double>> summary_columns(const RunSummary& s) {
  std::vector<std::pair<std::string, double>> c{
      {"speed", s.speed}, {"end_time", s.end_time}, {"steps", s.steps}, {"fragments", s.fragments}};
  for (const ProbeSummary& p : s.probes) {
    c.emplace_back(p.name + ".first_contact_t", p.first_contact_t);
    c.emplace_back(p.name + ".peak_p", p.peak_p);
    c.emplace_back(p.name + ".peak_t", p.peak_t);
    c.emplace_back(p.name + ".plateau_p", p.plateau_p);
  }
  for (const TargetSummary& target : s.targets) {
    c.emplace_back(target.name + ".impulse_x", target.impulse_x);
    c.emplace_back(target.name + ".impulse_y", target.impulse_y);
  }
  c.emplace_back("momentum_balance", s.momentum_balance);
  return c;
}

}  // namespace gannet::postproc
