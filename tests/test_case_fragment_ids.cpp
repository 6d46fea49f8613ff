// The .vtu files carry the stable fragment ids of fragments.csv and the particle ids: the default
// case (the bird that splits on the leading edge) to past the split, then every frame's
// `fragment` array is checked against fragments.csv's rows of the same time.

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using gannet::test::read_text;
using gannet::test::split;

class FragmentIds : public gannet::test::TempDirTest {};

/// fluid.pvd's (time, file) entries, in order.
std::vector<std::pair<double, fs::path>> pvd_entries(const fs::path& pvd) {
  std::vector<std::pair<double, fs::path>> out;
  const std::string text = read_text(pvd);
  const std::regex re(R"re(timestep="([^"]+)"[^>]*file="([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it)
    out.emplace_back(std::stod((*it)[1].str()), pvd.parent_path() / (*it)[2].str());
  return out;
}

TEST_F(FragmentIds, VtuFragmentsAreTheStableIdsOfFragmentsCsv) {
  // Reference: fragments.csv, whose ids the README defines as stable; the split is at about
  // 2 ms and the halves part further to 3 ms.
  const auto r = gannet::test::run_shell(
      std::string(GANNET_BINARY) + " run --set time.end=3.0e-3 --set output.vtk_interval=2.0e-4" +
          " --set output.render=false --set output.progress=false --out " + dir_.string(),
      dir_ / "run.log");
  ASSERT_EQ(r.code, 0) << r.output;

  // fragments.csv: time -> (stable id -> particles).
  std::map<double, std::map<int, int>> csv;
  const std::vector<std::string> lines = split(read_text(dir_ / "fragments.csv"), '\n');
  ASSERT_GT(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t,id,particles,area,cx,cy,vx,vy");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::vector<std::string> f = split(lines[i], ',');
    ASSERT_EQ(f.size(), 8u) << lines[i];
    csv[std::stod(f[0])][std::stoi(f[1])] = std::stoi(f[2]);
  }

  const auto frames = pvd_entries(dir_ / "fluid.pvd");
  ASSERT_EQ(frames.size(), csv.size());
  std::size_t split_frames = 0;
  for (const auto& [t, file] : frames) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkDataArray* fragment = reader->GetOutput()->GetPointData()->GetArray("fragment");
    vtkDataArray* id = reader->GetOutput()->GetPointData()->GetArray("id");
    ASSERT_NE(fragment, nullptr) << file;
    ASSERT_NE(id, nullptr) << file;
    std::map<int, int> counts;
    std::set<double> ids;
    for (vtkIdType k = 0; k < fragment->GetNumberOfTuples(); ++k) {
      const int f = static_cast<int>(fragment->GetTuple1(k));
      const double pid = id->GetTuple1(k);
      if (pid >= 0) {
        EXPECT_TRUE(ids.insert(pid).second) << "particle id " << pid << " twice";
      }
      if (f >= 0) {
        ++counts[f];
        EXPECT_GE(pid, 0.0) << "a wall node in fragment " << f;
      }
    }
    // The csv's time is printed with {} (shortest round trip), the .pvd's with 17 digits.
    const auto row = csv.lower_bound(t - 1e-12);
    ASSERT_NE(row, csv.end()) << t;
    ASSERT_LT(std::abs(row->first - t), 1e-12) << t;
    EXPECT_EQ(counts, row->second)
        << "t = " << t << " s: the .vtu's fragments differ from the csv's";
    if (counts.size() >= 2) ++split_frames;
  }
  EXPECT_GE(split_frames, 3u) << "the bird should have split in the last frames";
}

}  // namespace
