#pragma once
// Reading a case file: TOML -> CaseDef, with --set overrides, validated once. Every problem is an
// InputError naming the file, the line, the key, what is wrong and how to fix it.

#include <filesystem>
#include <string>
#include <vector>

#include "cases/case_def.hpp"
#include "structure/outline.hpp"

namespace gannet::cases {

/// Reads and validates the case file at `path`, after applying `overrides` ("PATH=VALUE", the
/// value in TOML syntax; an array of tables is addressed by its `name`). Throws InputError.
CaseDef read_case_file(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides);

/// Same as read_case_file for TOML text; `source` names it in messages (e.g. "<default>").
CaseDef read_case_string(const std::string& text, const std::string& source,
                         const std::vector<std::string>& overrides);

/// Fills every "auto" value (dt, end, scaling velocity, domain box) and checks the geometry
/// (a body overlapping a target, an empty body). Throws InputError. Idempotent.
CaseDef resolve_case(CaseDef def);

/// A target's wall at rest, as the case's geometry checks see it (a plate's segment, or the
/// outline of the built target's wall). Throws std::invalid_argument for an unknown type.
structure::Outline target_outline(const TargetDef& target);

/// Comment lines for the top of case.resolved.toml: the gannet version and commit that ran the
/// case (common/version.hpp), then one "# --set PATH=VALUE" per override, in order.
std::string provenance_comment(const CaseDef& def);

/// The case as TOML, every value explicit: what `case.resolved.toml` holds. Reading it back with
/// read_case_string gives the same CaseDef.
std::string to_toml(const CaseDef& def);

}  // namespace gannet::cases
