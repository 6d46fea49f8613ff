// gannet render, end to end: a short run of the default case (the bird above the leading edge),
// then its frames.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

/// Runs a shell command; returns its exit status (-1 when it did not exit normally).
int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + R"("\s*:\s*([-+0-9.eE]+))");
  if (!std::regex_search(json, m, re)) return std::nan("");
  return std::stod(m[1].str());
}

std::array<double, 2> json_pair(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + R"("\s*:\s*\[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\])");
  if (!std::regex_search(json, m, re)) return {std::nan(""), std::nan("")};
  return {std::stod(m[1].str()), std::stod(m[2].str())};
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("gannet_test_render_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    run_rc_ = run(std::string(GANNET_BINARY) +
                  " run --set time.end=3.4e-4 --set output.vtk_interval=1e-4"
                  " --set output.progress=false --out '" +
                  dir_->string() + "' > '" +
                  (fs::temp_directory_path() / "gannet_test_render_run.log").string() + "' 2>&1");
    if (run_rc_ == 0)
      render_rc_ =
          run(std::string(GANNET_BINARY) + " render '" + dir_->string() + "' --field pressure");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete dir_;
  }
  static fs::path* dir_;
  static int run_rc_, render_rc_;
};
fs::path* RenderTest::dir_ = nullptr;
int RenderTest::run_rc_ = -1;
int RenderTest::render_rc_ = -1;

TEST_F(RenderTest, RunAndRenderSucceed) {
  ASSERT_EQ(run_rc_, 0) << "gannet run failed";
  EXPECT_TRUE(fs::is_regular_file(*dir_ / "fluid.pvd"));
  ASSERT_EQ(render_rc_, 0) << "gannet render failed";
  EXPECT_TRUE(fs::is_regular_file(*dir_ / "render" / "frame_00000.png"));
  EXPECT_TRUE(fs::is_regular_file(*dir_ / "render" / "view.json"));
}

TEST_F(RenderTest, FrameHasTheSizeOfViewJson) {
  // The height is the default 720 px; the width fits the view's aspect, even for the video.
  ASSERT_EQ(render_rc_, 0);
  const std::string png = slurp(*dir_ / "render" / "frame_00000.png");
  ASSERT_GE(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  const std::string json = slurp(*dir_ / "render" / "view.json");
  EXPECT_EQ(be32(16), static_cast<unsigned>(json_number(json, "width")));
  EXPECT_EQ(be32(20), 720u);
  EXPECT_EQ(be32(16) % 2, 0u);
  EXPECT_GE(be32(16), 640u);
  EXPECT_LE(be32(16), 1600u);
}

TEST_F(RenderTest, PressureRangeIsRoundAndCentredOnZero) {
  ASSERT_EQ(render_rc_, 0);
  const auto range = json_pair(slurp(*dir_ / "render" / "view.json"), "range");
  EXPECT_EQ(range[0], -range[1]);
  EXPECT_GT(range[1], 0.0);
  // Reference: a round number, 1, 2, 2.5 or 5 x 10^k times an integer of at most 3.
  const double decade = std::pow(10.0, std::floor(std::log10(range[1])));
  const double mantissa = range[1] / decade;
  EXPECT_NEAR(mantissa * 2.0, std::round(mantissa * 2.0), 1e-9) << range[1];
}

TEST_F(RenderTest, TheAnimationHasItsIndexFirst) {
  // +faststart: the mp4's moov atom (the index) comes before mdat (the frames).
  ASSERT_EQ(render_rc_, 0);
  const fs::path mp4 = *dir_ / "render" / "animation.mp4";
  if (!fs::exists(mp4)) GTEST_SKIP() << "no ffmpeg: no animation.mp4";
  const std::string bytes = slurp(mp4);
  const auto moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

TEST_F(RenderTest, FluidColoursSitWhereTheFluidIs) {
  ASSERT_EQ(render_rc_, 0);
  vtkNew<vtkPNGReader> reader;
  const std::string file = (*dir_ / "render" / "frame_00000.png").string();
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[1], 720);
  const int width = dims[0];
  const int nc = img->GetNumberOfScalarComponents();
  ASSERT_GE(nc, 3);
  // vtkPNGReader puts row 0 at the bottom; view.json counts rows from the top.
  auto rgb = [&](int col, int row_from_top) {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] =
          static_cast<int>(img->GetScalarComponentAsDouble(col, dims[1] - 1 - row_from_top, 0, k));
    return c;
  };
  const std::array<int, 3> white{255, 255, 255};

  // Not one flat colour.
  std::set<std::array<int, 3>> colours;
  for (int r = 0; r < 720; r += 7)
    for (int c = 0; c < width; c += 7) colours.insert(rgb(c, r));
  EXPECT_GT(colours.size(), 10u);

  const std::string json = slurp(*dir_ / "render" / "view.json");
  const double scale = json_number(json, "scale_px_per_m");
  const auto origin = json_pair(json, "origin_px");
  ASSERT_TRUE(std::isfinite(scale) && scale > 0) << json;
  ASSERT_TRUE(std::isfinite(origin[0]) && std::isfinite(origin[1])) << json;
  auto at = [&](double x, double y) {
    const int col = static_cast<int>(std::floor(origin[0] + scale * x));
    const int row = static_cast<int>(std::floor(origin[1] - scale * y));
    EXPECT_TRUE(col >= 0 && col < width && row >= 0 && row < 720) << x << ", " << y;
    return rgb(std::clamp(col, 0, width - 1), std::clamp(row, 0, 719));
  };
  // The bird: R = 60 mm, its nose tip at (0, 15 mm), the nose's centre at (0, 75 mm).
  EXPECT_NE(at(0.0, 0.1), white) << "the bird's middle is background";
  EXPECT_EQ(at(-0.065, 0.02), white) << "beside the bird's nose is not background";
}

TEST(Render, FragmentsTakeTheirStableIdsColour) {
  // The bird before it splits is fragment 0 of fragments.csv: ColorBrewer Dark2's first colour,
  // #1b9e77, and the only id in the legend.
  const fs::path dir =
      fs::temp_directory_path() / ("gannet_test_render_fragment_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(
      run(std::string(GANNET_BINARY) +
          " run --set time.end=2e-4 --set output.vtk_interval=1e-4 --set output.progress=false"
          " --set output.render=false --out '" +
          dir.string() + "' > /dev/null 2>&1"),
      0);
  ASSERT_EQ(run(std::string(GANNET_BINARY) + " render '" + dir.string() +
                "' --field fragment > /dev/null 2>&1"),
            0);
  const std::string json = slurp(dir / "render" / "view.json");
  EXPECT_NE(json.find("\"fragments_coloured\": [0]"), std::string::npos) << json;
  vtkNew<vtkPNGReader> reader;
  const std::string file = (dir / "render" / "frame_00001.png").string();
  reader->SetFileName(file.c_str());
  reader->Update();
  int dims[3];
  reader->GetOutput()->GetDimensions(dims);
  const double scale = json_number(json, "scale_px_per_m");
  const auto origin = json_pair(json, "origin_px");
  const int col = static_cast<int>(origin[0]), row = static_cast<int>(origin[1] - scale * 0.1);
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<int>(
        reader->GetOutput()->GetScalarComponentAsDouble(col, dims[1] - 1 - row, 0, k));
  EXPECT_EQ(c, (std::array<int, 3>{27, 158, 119}));
  fs::remove_all(dir);
}

TEST(Render, MissingFolderIsBadInput) {
  const fs::path missing = fs::temp_directory_path() / "gannet_test_render_no_such_folder";
  std::error_code ec;
  fs::remove_all(missing, ec);
  EXPECT_EQ(run(std::string(GANNET_BINARY) + " render '" + missing.string() + "' 2>/dev/null"), 2);
}

TEST(Render, FolderWithoutPvdIsBadInput) {
  const fs::path empty =
      fs::temp_directory_path() / ("gannet_test_render_empty_" + std::to_string(::getpid()));
  fs::create_directories(empty);
  EXPECT_EQ(run(std::string(GANNET_BINARY) + " render '" + empty.string() + "' 2>/dev/null"), 2);
  fs::remove_all(empty);
}

}  // namespace
