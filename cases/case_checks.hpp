#pragma once
// The checks of a case that look at several of its parts together, once its "auto" values are
// filled in (resolve_case): bodies that overlap, targets that cross or lie on each other, a
// monitor far from its target, and scales that no double resolves (a domain of more than 10^7
// spacings, more than 10^6 s of simulated time). Each problem is an InputError at the key to
// change. What may be meant (a line probe's time after an end time shortened by --set) is a
// warning.

#include <string>
#include <vector>

#include "cases/case_def.hpp"
#include "structure/outline.hpp"

namespace gannet::cases {

/// The largest extent of the domain box, in spacings: beyond it, coordinates lose the spacing's
/// precision (and the "auto" box of a body at 1e308 m is infinite).
inline constexpr double kMaxDomainSpacings = 1e7;
/// The longest simulated time, s: gannet simulates impacts and flows of milliseconds to seconds.
inline constexpr double kMaxEndTime = 1e6;

/// The outline of a body's shape, closed, m: a rectangle's 4 corners, a bird_hemi's nose sampled
/// at about h/2.
structure::Outline body_outline(const BodyDef& body, double h);

/// Which values of the case were "auto" before it was resolved, for the messages.
struct AutoValues {
  bool domain = false;  ///< [domain] box
  bool end = false;     ///< [time] end
};

/// Throws InputError for the first problem among the parts of a resolved case; `outlines` are
/// its targets' walls at rest, in order.
void check_case_consistency(const CaseDef& def, const std::vector<structure::Outline>& outlines,
                            const AutoValues& was);

/// What a run prints before it starts, one line each: line probe times after the end time.
std::vector<std::string> case_warnings(const CaseDef& def);

}  // namespace gannet::cases
