// The symmetry study of `gannet validate`: the bird on the symmetric leading edge (its lateral
// impulse, its two halves and their centroids), and the off-axis bird against its mirror image
// (studies.hpp). The plate runs' lateral impulses are bookkeeping's (every run).

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "validation/format.hpp"
#include "validation/metrics.hpp"
#include "validation/studies.hpp"

namespace gannet::validation {

namespace {

/// The impulse of the edge along x, N s/m.
double lateral_impulse(const Table& h) {
  return step_integral(h.column("t"), h.column("edge.fx"));
}

/// The frames of fragments.csv: each frame's time and its rows' indices.
struct Frame {
  double t = 0.0;  ///< s
  std::vector<std::size_t> rows;
};

std::vector<Frame> frames_of(const Table& f) {
  std::vector<Frame> frames;
  const auto& t = f.column("t");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (frames.empty() || t[k] != frames.back().t) frames.push_back({t[k], {}});
    frames.back().rows.push_back(k);
  }
  return frames;
}

Split split_at(const Table& f, const Frame& frame) {
  std::vector<double> area, cx, cy;
  for (std::size_t k : frame.rows)
    area.push_back(f.column("area")[k]), cx.push_back(f.column("cx")[k]),
        cy.push_back(f.column("cy")[k]);
  return split_of(area, cx, cy);
}

}  // namespace

void Studies::symmetry(std::size_t edge, std::size_t offset, std::size_t mirrored) {
  const Run& r = plan_.runs[edge];
  const double h = r.spacing();
  std::string csv = fmt::format(
      "# gannet validate: the bird on the symmetric leading edge, its two largest fragments and "
      "the spray at every frame\n# h_m = {}\n# t0_s = {}\n# T_s = {}\n# half_share = {}\n"
      "t_s,total_m2,left_area_m2,right_area_m2,left_cx_m,left_cy_m,right_cx_m,right_cy_m,"
      "spray_count,spray_area_m2\n",
      h, r.t0.value_or(0.0), r.duration(), kEdgeHalfShare);
  const std::string m_u0 = "m u0";
  const std::string lat_name = "lateral impulse on the symmetric leading edge";
  const std::string lat_tol = fmt::format("under {:g}% of m u0", 100 * kEdgeLateralTolerance);
  const std::string when_name = fmt::format(
      "the two halves, first frame after t0 + L/u0 with each ≥ {:g}%", 100 * kEdgeHalfShare);
  const std::string area_name = "the two halves' areas";
  const std::string area_tol = fmt::format("within {:g}% of each other", 100 * kEdgeAreaTolerance);
  const std::string mirror_name = "the two halves' centroids mirrored (x → −x)";
  const std::string mirror_tol = fmt::format("within {:g} h", kEdgeMirrorTolerance);
  const std::string ref_name = "the halves' shares of the area (REFERENCE)";
  const std::string ref_tol = fmt::format("each {:g}-{:g}%, together ≥ {:g}%", 100 * kEdgeHalvesMin,
                                          100 * kEdgeHalvesMax, 100 * kEdgeHalvesTogether);
  const std::string spray_name = "spray: every fragment but the two halves";
  const auto fail_edge = [&](const std::string& why) {
    write("symmetry.csv", csv);
    res_.checks.push_back(not_measured("symmetry", lat_name, "0", why, lat_tol));
    res_.checks.push_back(not_measured("symmetry", when_name, "a split", why, "found"));
    res_.checks.push_back(not_measured("symmetry", area_name, "equal", why, area_tol));
    res_.checks.push_back(not_measured("symmetry", mirror_name, "mirror images", why, mirror_tol));
    res_.checks.push_back(not_measured("symmetry", ref_name, "two halves", why, ref_tol));
  };
  res_.plots.push_back(
      {{"symmetry",
        "symmetry.png",
        {"symmetry.csv"},
        "The bird on the symmetric leading edge: the shares of the fluid area of its two largest "
        "fragments and of the spray against (t − t0) u0/L, the frame measured, and, while the "
        "two are halves, how far their centroids are from mirror images, in h.",
        {}},
       "symmetry.py"});
  if (!usable(r)) {
    fail_edge(r.problem);
  } else {
    const std::size_t before = res_.checks.size();
    try {
      const Table& hist = *r.history;
      const double p0 = r.rho * hist.column("area")[0] * r.u0;  // m u0, N s/m
      const double lateral = lateral_impulse(hist);
      res_.checks.push_back(checked(
          "symmetry", lat_name, fmt::format("0; m u0 = {:.4g} N s/m", p0),
          fmt::format("{:+.4g} N s/m = {:.3f}% of m u0", lateral, 100 * std::abs(lateral) / p0),
          lat_tol, std::abs(lateral) / p0 < kEdgeLateralTolerance));
      const Table frags = read_table(r.dir / "fragments.csv");
      const std::vector<Frame> frames = frames_of(frags);
      const Frame* chosen = nullptr;
      Split split;
      for (const Frame& f : frames) {
        const Split s = split_at(frags, f);
        csv +=
            fmt::format("{},{},{},{},{},{},{},{},{},{}\n", f.t, s.total, s.left_area, s.right_area,
                        s.left_cx, s.left_cy, s.right_cx, s.right_cy, s.spray_count, s.spray_area);
        if (!chosen && f.t >= *r.t0 + r.duration() * (1.0 - 1e-9) &&
            s.smaller_share() >= kEdgeHalfShare)
          chosen = &f, split = s;
      }
      write("symmetry.csv", csv);
      if (!chosen)
        throw std::runtime_error(fmt::format(
            "no frame after t0 + L/u0 = {:.4g} ms has two fragments of at least {:g}% each "
            "({} frames in fragments.csv)",
            1e3 * (*r.t0 + r.duration()), 100 * kEdgeHalfShare, frames.size()));
      res_.checks.push_back(checked("symmetry", when_name, "a split",
                                    fmt::format("at t = {:.4g} ms", 1e3 * chosen->t), "found",
                                    true));
      const double mean = 0.5 * (split.left_area + split.right_area);
      const double diff = std::abs(split.left_area - split.right_area) / mean;
      res_.checks.push_back(
          checked("symmetry", area_name, "equal",
                  fmt::format("{:.3f}% apart (left {:.6g} mm², right {:.6g} mm²)", 100 * diff,
                              1e6 * split.left_area, 1e6 * split.right_area),
                  area_tol, diff <= kEdgeAreaTolerance));
      const double dx = split.left_cx + split.right_cx, dy = split.left_cy - split.right_cy;
      const double off = std::hypot(dx, dy) / h;
      res_.checks.push_back(checked(
          "symmetry", mirror_name, "mirror images",
          fmt::format("{:.3f} h apart (Δx {:+.3f} mm, Δy {:+.3f} mm; left ({:.2f}, {:.2f}) mm)",
                      off, 1e3 * dx, 1e3 * dy, 1e3 * split.left_cx, 1e3 * split.left_cy),
          mirror_tol, off <= kEdgeMirrorTolerance));
      const double l = split.left_area / split.total, rr = split.right_area / split.total;
      res_.checks.push_back(checked(
          "symmetry", ref_name, "two halves of equal area, the rest spray",
          fmt::format("{:.2f}% and {:.2f}%, together {:.2f}%", 100 * l, 100 * rr, 100 * (l + rr)),
          ref_tol,
          l >= kEdgeHalvesMin && l <= kEdgeHalvesMax && rr >= kEdgeHalvesMin &&
              rr <= kEdgeHalvesMax && l + rr >= kEdgeHalvesTogether));
      res_.checks.push_back(
          reported("symmetry", spray_name, "reported",
                   fmt::format("{} fragments, {:.3f}% of the area", split.spray_count,
                               100 * split.spray_area / split.total)));
    } catch (const std::exception& e) {
      res_.checks.resize(before);
      fail_edge(e.what());
    }
  }

  // The off-axis bird and its mirror image: the same impact, so opposite lateral impulses.
  const Run& a = plan_.runs[offset];
  const Run& b = plan_.runs[mirrored];
  const std::string pair_name = "off-axis bird and its mirror image: lateral impulses";
  const std::string pair_ref = "opposite: I(mirrored) = −I(given)";
  const std::string pair_tol =
      fmt::format("|sum| under {:g}% of m u0", 100 * kEdgeLateralTolerance);
  if (!a.history || !b.history) {
    res_.checks.push_back(
        not_measured("symmetry", pair_name, pair_ref, a.history ? b.problem : a.problem, pair_tol));
    return;
  }
  try {
    const double p0 = a.rho * a.history->column("area")[0] * a.u0;
    const double ia = lateral_impulse(*a.history), ib = lateral_impulse(*b.history);
    res_.checks.push_back(checked(
        "symmetry", pair_name, pair_ref,
        fmt::format("{:+.4g} and {:+.4g} N s/m ({:+.3f}% and {:+.3f}% of m u0); sum {:.3f}%", ia,
                    ib, 100 * ia / p0, 100 * ib / p0, 100 * std::abs(ia + ib) / p0),
        pair_tol, std::abs(ia + ib) / p0 < kEdgeLateralTolerance));
  } catch (const std::exception& e) {
    res_.checks.push_back(not_measured("symmetry", pair_name, pair_ref, e.what(), pair_tol));
  }
}

}  // namespace gannet::validation
