// postproc writers: CSV history and profiles, VTK .vtu/.vtp read back by VTK's own readers, the
// .pvd collection, and the atomic-write contract (no temporary left, a missing folder named).

#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "postproc/history.hpp"
#include "postproc/profile.hpp"
#include "postproc/vtk_output.hpp"
#include "support/support.hpp"

namespace fs = std::filesystem;
using namespace gannet::postproc;

namespace {

using gannet::test::read_text;

std::vector<std::string> lines_of(const std::string& text) {
  return gannet::test::split(text, '\n');
}

// A fresh, empty folder per test.
class PostprocTest : public gannet::test::TempDirTest {
 protected:
  // Every file name in the folder, to check that no temporary is left behind.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
};

// A unit square as two triangles: nodes 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1), in mm.
struct SquareFrame {
  std::vector<double> x{0.0, 1e-3, 1e-3, 0.0}, y{0.0, 0.0, 1e-3, 1e-3};
  std::vector<double> vx{0.0, 1.0, -100.25, 3.0}, vy{0.0, 2.0, 50.5, 4.0};
  std::vector<double> p{0.0, 1.0e5, 2.5e6, -3.0};
  std::vector<std::uint8_t> free_surface{1, 0, 4, 0};  // any nonzero means "on the surface"
  std::vector<int> fragment{0, 0, 1, -1};
  std::vector<int> triangles{0, 1, 2, 0, 2, 3};
  std::vector<std::int64_t> id{7, 3, 9000000000, -1};  // particle ids; -1: a wall node
  FluidFrame frame() const { return {x, y, vx, vy, p, free_surface, fragment, triangles, id}; }
};

}  // namespace

TEST_F(PostprocTest, HistoryRoundTrip) {
  History h({"t_s", "force_N_per_m"});
  const double third = 1.0 / 3.0;  // needs all 17 digits to read back exactly
  h.add_row({0.0, 1.5});
  h.add_row({5.1e-3, third});
  h.write(dir_ / "history.csv");

  const auto lines = lines_of(read_text(dir_ / "history.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "t_s,force_N_per_m");
  EXPECT_EQ(lines[1], "0,1.5");
  const auto comma = lines[2].find(',');
  ASSERT_NE(comma, std::string::npos);
  EXPECT_EQ(std::strtod(lines[2].c_str(), nullptr), 5.1e-3);  // reference: the value written
  EXPECT_EQ(std::strtod(lines[2].c_str() + comma + 1, nullptr), third);

  EXPECT_EQ(h.rows(), 2u);
  EXPECT_EQ(h.columns().size(), 2u);
  EXPECT_EQ(h.column("t_s"), (std::vector<double>{0.0, 5.1e-3}));
  EXPECT_EQ(h.row(1)[1], third);
  EXPECT_THROW(h.column("missing"), std::out_of_range);
  EXPECT_EQ(listing(), std::vector<std::string>{"history.csv"});
}

TEST_F(PostprocTest, HistoryRejectsNonFiniteNamingTheColumn) {
  History h({"t_s", "energy_J_per_m"});
  try {
    h.add_row({1e-3, std::numeric_limits<double>::quiet_NaN()});
    FAIL() << "NaN accepted";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("energy_J_per_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(h.add_row({std::numeric_limits<double>::infinity(), 0.0}), std::domain_error);
  EXPECT_EQ(h.rows(), 0u);  // a rejected row is not kept
}

TEST_F(PostprocTest, HistoryRejectsRowSizeMismatchAndBadHeaders) {
  History h({"a", "b", "c"});
  EXPECT_THROW(h.add_row({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(h.add_row({1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  EXPECT_EQ(h.rows(), 0u);
  EXPECT_THROW(History({"a", "a"}), std::invalid_argument);
  EXPECT_THROW(History({"a,b"}), std::invalid_argument);
  EXPECT_THROW(History(std::vector<std::string>{}), std::invalid_argument);
}

TEST_F(PostprocTest, ProfileFileNameAndCsv) {
  EXPECT_EQ(profile_file_name("wall", 5.1e-3), "wall_00005100.csv");
  EXPECT_EQ(profile_file_name("wall", 0.0), "wall_00000000.csv");
  EXPECT_EQ(profile_file_name("cut", 1.2345678e-3), "cut_00001235.csv");  // rounded to 1 µs
  EXPECT_THROW(profile_file_name("a/b", 0.0), std::invalid_argument);
  EXPECT_THROW(profile_file_name("wall", -1e-6), std::invalid_argument);

  const std::vector<double> s{0.0, 0.5e-3}, x{0.0, 0.5e-3}, y{0.0, 0.0}, p{2.0e5, 1.25e5};
  const auto path = dir_ / profile_file_name("wall", 5.1e-3);
  write_profile_csv(path, s, x, y, p);
  const auto lines = lines_of(read_text(path));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "s,x,y,p");
  EXPECT_EQ(lines[2], "0.0005,0.0005,0,125000");

  const std::vector<double> short_p{1.0};
  EXPECT_THROW(write_profile_csv(path, s, x, y, short_p), std::invalid_argument);
  const std::vector<double> nan_p{0.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THROW(write_profile_csv(path, s, x, y, nan_p), std::domain_error);
  EXPECT_EQ(lines_of(read_text(path))[2], "0.0005,0.0005,0,125000");  // the good file is kept
}

TEST_F(PostprocTest, FluidVtuReadsBack) {
  const SquareFrame sq;
  const auto path = dir_ / "fluid_000001.vtu";
  write_fluid_vtu(path, sq.frame());

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfPoints(), 4);
  ASSERT_EQ(grid->GetNumberOfCells(), 2);
  EXPECT_EQ(grid->GetCellType(0), VTK_TRIANGLE);
  vtkNew<vtkIdList> ids;
  grid->GetCellPoints(1, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  EXPECT_EQ(ids->GetId(1), 2);
  double pt[3];
  grid->GetPoint(2, pt);
  EXPECT_EQ(pt[0], 1e-3);
  EXPECT_EQ(pt[2], 0.0);

  // Reference: the input arrays, stored as doubles, so exact.
  auto* pd = grid->GetPointData();
  auto* pressure = pd->GetArray("pressure");
  ASSERT_NE(pressure, nullptr);
  EXPECT_EQ(pressure->GetTuple1(2), 2.5e6);
  auto* velocity = pd->GetArray("velocity");
  ASSERT_NE(velocity, nullptr);
  ASSERT_EQ(velocity->GetNumberOfComponents(), 3);
  EXPECT_EQ(velocity->GetComponent(2, 0), -100.25);
  EXPECT_EQ(velocity->GetComponent(2, 1), 50.5);
  EXPECT_EQ(velocity->GetComponent(2, 2), 0.0);
  auto* free_surface = pd->GetArray("free_surface");
  ASSERT_NE(free_surface, nullptr);
  EXPECT_EQ(free_surface->GetTuple1(2), 1.0);
  EXPECT_EQ(free_surface->GetTuple1(1), 0.0);
  auto* fragment = pd->GetArray("fragment");
  ASSERT_NE(fragment, nullptr);
  EXPECT_EQ(fragment->GetTuple1(3), -1.0);
  EXPECT_EQ(fragment->GetTuple1(2), 1.0);
  // Reference: the ids as given, 64-bit (9e9 does not fit in 32 bits), -1 on the wall node.
  auto* id = pd->GetArray("id");
  ASSERT_NE(id, nullptr);
  EXPECT_EQ(id->GetDataTypeSize(), 8);
  EXPECT_EQ(id->GetTuple1(2), 9.0e9);
  EXPECT_EQ(id->GetTuple1(3), -1.0);
  EXPECT_EQ(listing(), std::vector<std::string>{"fluid_000001.vtu"});
}

TEST_F(PostprocTest, FluidVtuRejectsBadInput) {
  SquareFrame sq;
  sq.triangles = {0, 1, 4};
  EXPECT_THROW(write_fluid_vtu(dir_ / "bad.vtu", sq.frame()), std::invalid_argument);
  sq.triangles = {0, 1};
  EXPECT_THROW(write_fluid_vtu(dir_ / "bad.vtu", sq.frame()), std::invalid_argument);
  sq = SquareFrame{};
  sq.p.pop_back();
  EXPECT_THROW(write_fluid_vtu(dir_ / "bad.vtu", sq.frame()), std::invalid_argument);
  sq = SquareFrame{};
  sq.id.pop_back();
  EXPECT_THROW(write_fluid_vtu(dir_ / "bad.vtu", sq.frame()), std::invalid_argument);
  EXPECT_TRUE(listing().empty());
}

TEST_F(PostprocTest, PolylinesVtpReadsBack) {
  std::vector<Polyline> lines(2);
  lines[0] = {"plate", {0.0, 0.1, 0.2}, {0.0, 0.0, 0.0},
              false,   {1.0, 2.0, 3.0}, {-4.0, -5.0, -6.0}};
  lines[1] = {"nose", {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, true, {}, {}};
  const auto path = dir_ / "targets_000001.vtp";
  write_polylines_vtp(path, lines);

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), 6);
  ASSERT_EQ(poly->GetNumberOfCells(), 2);
  EXPECT_EQ(poly->GetCellType(0), VTK_POLY_LINE);
  vtkNew<vtkIdList> ids;
  poly->GetCellPoints(1, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 4);  // closed: the first node repeated at the end
  EXPECT_EQ(ids->GetId(0), 3);
  EXPECT_EQ(ids->GetId(3), 3);

  auto* target = poly->GetCellData()->GetArray("target");
  ASSERT_NE(target, nullptr);
  EXPECT_EQ(target->GetTuple1(1), 1.0);
  auto* name = vtkStringArray::SafeDownCast(poly->GetCellData()->GetAbstractArray("name"));
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->GetValue(0), "plate");
  auto* force = poly->GetPointData()->GetArray("force");
  ASSERT_NE(force, nullptr);
  EXPECT_EQ(force->GetComponent(1, 0), 2.0);
  EXPECT_EQ(force->GetComponent(1, 1), -5.0);
  EXPECT_TRUE(std::isnan(force->GetComponent(4, 0)));  // "nose" has no forces

  lines[1].fx = {1.0};
  EXPECT_THROW(write_polylines_vtp(path, lines), std::invalid_argument);
  EXPECT_EQ(listing(), std::vector<std::string>{"targets_000001.vtp"});
}

TEST_F(PostprocTest, PvdParsesWithBothTimesteps) {
  PvdSeries series;
  const double t1 = 1.0 / 3.0 * 1e-3;  // needs full precision to read back exactly
  series.add(0.0, "fluid_000000.vtu");
  series.add(t1, "fluid_000001.vtu");
  EXPECT_THROW(series.add(std::numeric_limits<double>::quiet_NaN(), "x.vtu"),
               std::invalid_argument);
  EXPECT_EQ(series.size(), 2u);
  const auto path = dir_ / "fluid.pvd";
  series.write(path);

  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(path.c_str());
  ASSERT_EQ(parser->Parse(), 1);
  auto* root = parser->GetRootElement();
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  auto* collection = root->FindNestedElementWithName("Collection");
  ASSERT_NE(collection, nullptr);
  ASSERT_EQ(collection->GetNumberOfNestedElements(), 2);
  auto* second = collection->GetNestedElement(1);
  EXPECT_STREQ(second->GetName(), "DataSet");
  EXPECT_EQ(std::strtod(second->GetAttribute("timestep"), nullptr), t1);
  EXPECT_STREQ(second->GetAttribute("file"), "fluid_000001.vtu");
  EXPECT_STREQ(collection->GetNestedElement(0)->GetAttribute("file"), "fluid_000000.vtu");
  EXPECT_EQ(listing(), std::vector<std::string>{"fluid.pvd"});
}

TEST_F(PostprocTest, WritesAreAtomicAndAMissingFolderIsNamed) {
  // Overwriting replaces the file and leaves no temporary beside it.
  History h({"t_s"});
  h.add_row({1.0});
  h.write(dir_ / "history.csv");
  h.add_row({2.0});
  h.write(dir_ / "history.csv");
  EXPECT_EQ(lines_of(read_text(dir_ / "history.csv")).size(), 3u);
  const SquareFrame sq;
  write_fluid_vtu(dir_ / "f.vtu", sq.frame());
  write_fluid_vtu(dir_ / "f.vtu", sq.frame());
  write_polylines_vtp(dir_ / "t.vtp", {{"plate", {0.0, 1.0}, {0.0, 0.0}, false, {}, {}}});
  PvdSeries pvd;
  pvd.add(0.0, "f.vtu");
  pvd.write(dir_ / "fluid.pvd");
  EXPECT_EQ(listing(), (std::vector<std::string>{"f.vtu", "fluid.pvd", "history.csv", "t.vtp"}));

  const auto missing = dir_ / "no_such_folder";
  const auto expect_named = [](const fs::path& path, const auto& write) {
    try {
      write(path);
      ADD_FAILURE() << "no error writing " << path;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  };
  expect_named(missing / "history.csv", [&](const fs::path& p) { h.write(p); });
  expect_named(missing / "wall_00000000.csv", [&](const fs::path& p) {
    const std::vector<double> v{0.0};
    write_profile_csv(p, v, v, v, v);
  });
  expect_named(missing / "f.vtu", [&](const fs::path& p) { write_fluid_vtu(p, sq.frame()); });
  expect_named(missing / "t.vtp", [&](const fs::path& p) {
    write_polylines_vtp(p, {{"plate", {0.0, 1.0}, {0.0, 0.0}, false, {}, {}}});
  });
  expect_named(missing / "fluid.pvd", [&](const fs::path& p) { pvd.write(p); });
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_EQ(listing().size(), 4u);
}
