// The front probe (README, "[[probe]]"): its history columns <name>.x and <name>.y follow the far
// end of the wet run of wall nodes from the node nearest `at`. A small water column collapses at
// a wall and its surge front runs along the floor while the column falls; an off-axis jet on a
// cylinder wets it across the outline's first node, which a closed target's run passes.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::test::read_text;
using gannet::test::split;

// A column a = 40 mm wide and 2a high at the left wall of a floor, as cases/dam_break.toml at a
// quarter of its size: h = 4 mm (10 x 20 particles), seeded 0.6 h off the walls, to 0.12 s
// (T = t sqrt(2 g/a) = 2.7, where Martin and Moyce's front is at Z = x/a = 3.2).
constexpr double kA = 0.04;  // m
const char* const kColumn = R"([case]
name = "column"

[fluid]
density = 1000.0
viscosity = 1.0e-3
gravity = [0.0, -9.81]
spacing = 4.0e-3
scaling_velocity = 1.25
contact_distance = 0.7
wall_condition = "no_slip"

[time]
dt = 1.0e-3
end = 0.12

[coupling]
scheme = "one_way"

[output]
vtk_interval = 0.0
progress = false

[[body]]
name = "water"
shape = "rectangle"
center = [0.0212, 0.0412]
size = [0.0376, 0.0776]

[[target]]
name = "floor"
type = "rigid_plate"
start = [-0.002, 0.0]
end = [0.3, 0.0]

[[target]]
name = "left_wall"
type = "rigid_plate"
start = [0.0, 0.1]
end = [0.0, 0.002]

[[probe]]
name = "front"
type = "front"
target = "floor"
at = [0.0, 0.0]

[[probe]]
name = "column"
type = "front"
target = "left_wall"
at = [0.0, 0.0]
)";

/// history.csv as columns by name.
struct History {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    std::vector<double> c;
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == name)
        for (const auto& r : rows) c.push_back(r[j]);
    return c;
  }
};

History read_history(const fs::path& file) {
  History h;
  for (const std::string& line : split(read_text(file), '\n')) {
    if (line.empty()) continue;
    if (h.names.empty()) {
      h.names = split(line, ',');
      continue;
    }
    std::vector<double> row;
    for (const std::string& cell : split(line, ','))
      row.push_back(std::strtod(cell.c_str(), nullptr));
    h.rows.push_back(row);
  }
  return h;
}

class FrontProbe : public gannet::test::TempDirTest {
 protected:
  /// Runs `gannet ARGS`; returns its exit code.
  int gannet(const std::string& args) const {
    const gannet::test::CommandResult r =
        gannet::test::run_shell(fmt::format("'{}' {}", GANNET_BINARY, args), dir_ / "gannet.log");
    return r.code;
  }
  /// Runs gannet on `args` into the test's folder out/; returns its history.
  History run(const std::string& args) const {
    EXPECT_EQ(gannet(fmt::format("run {} --out '{}'", args, (dir_ / "out").string())), 0)
        << read_text(dir_ / "gannet.log");
    return read_history(dir_ / "out" / "history.csv");
  }
};

TEST_F(FrontProbe, TheSurgeFrontRunsAlongTheFloorAsTheColumnFalls) {
  const History h = run(fmt::format("'{}'", write(kColumn).string()));
  const std::vector<double> x = h.column("front.x"), y = h.column("front.y");
  const std::vector<double> cx = h.column("column.x"), cy = h.column("column.y");
  ASSERT_EQ(x.size(), 121u);
  ASSERT_EQ(cy.size(), 121u);
  const double h_spacing = 4.0e-3;  // m
  // At rest the wet floor ends under the column's corner, within the contact distance and a node
  // of it; the wet wall ends at the column's top, 2a, within as much.
  EXPECT_NEAR(x.front(), kA, 1.5 * h_spacing);
  EXPECT_NEAR(cy.front(), 2 * kA, 1.5 * h_spacing);
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(y[k], 0.0) << "row " << k;   // on the floor
    EXPECT_EQ(cx[k], 0.0) << "row " << k;  // on the wall
    // The front never falls back by more than a node (a node is about h), the column never rises
    // by more than one.
    if (k == 0) continue;
    EXPECT_GT(x[k], x[k - 1] - 1.5 * h_spacing) << "row " << k;
    EXPECT_LT(cy[k], cy[k - 1] + 1.5 * h_spacing) << "row " << k;
  }
  // By T = 2.7 the experiment's front is at Z = 3.2 and its column at H = 0.4 (by T = t
  // sqrt(g/a) = 1.9, H = h/(2a)): the front has run past 2.5 a, the column fallen below 0.8 x 2a.
  EXPECT_GT(x.back(), 2.5 * kA);
  EXPECT_LT(cy.back(), 0.8 * 2 * kA);
}

TEST_F(FrontProbe, AStoppedRunResumesToTheSameFront) {
  // The probe reads each step's mesh and keeps no state of its own: a run stopped at 0.06 s, as
  // the front runs, and resumed writes the history of the run that was not stopped.
  const fs::path file = write(kColumn);
  ASSERT_EQ(gannet(fmt::format("run '{}' --out '{}'", file.string(), (dir_ / "whole").string())),
            0);
  const fs::path stopped = dir_ / "stopped";
  ASSERT_EQ(
      gannet(fmt::format("run '{}' --out '{}' --stop-after 60", file.string(), stopped.string())),
      143);
  ASSERT_EQ(gannet(fmt::format("run --resume '{}'", stopped.string())), 0)
      << read_text(dir_ / "gannet.log");
  const std::string whole = read_text(dir_ / "whole" / "history.csv");
  EXPECT_NE(whole.find("front.x"), std::string::npos);
  EXPECT_TRUE(whole == read_text(stopped / "history.csv"));
}

TEST_F(FrontProbe, OnAClosedTargetTheWetRunPassesTheFirstNode) {
  // The jet of cases/jet_cylinder.toml, 20 mm long and 8 mm left of the axis, for 1 ms: it wets
  // the cylinder's top more to the left than to the right. The circle's node 0 is at its top
  // and its nodes run clockwise, so the run to the left goes from node 0 back to the last node:
  // the front is there, on the circle, left of the axis.
  const History h =
      run(fmt::format("'{}/cases/jet_cylinder.toml' --set 'probe.top.type=\"front\"' "
                      "--set 'body.jet.center=[-0.008, 0.011]' --set 'body.jet.size=[0.02, 0.02]' "
                      "--set time.end=1e-3 --set output.vtk_interval=0 --set output.progress=false",
                      GANNET_SOURCE_DIR));
  const std::vector<double> x = h.column("top.x"), y = h.column("top.y");
  ASSERT_FALSE(x.empty());
  EXPECT_EQ(x.front(), 0.0);  // dry at rest: the node itself, the top
  EXPECT_LT(x.back(), -0.002);
  EXPECT_NEAR(std::hypot(x.back(), y.back() + 0.02), 0.02, 1e-9);
}

}  // namespace
