#include "cases/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/version.hpp"

namespace gannet::cases {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagic = "gannet checkpoint\n";
/// The layout of the file around the payload; the payload's own fields are tagged.
constexpr std::uint32_t kFormat = 2;
constexpr std::size_t kKept = 2;

/// The checkpoint files of a run, newest (highest step) first.
std::vector<fs::path> checkpoint_files(const fs::path& run_dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(checkpoint_folder(run_dir), ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec) && name.rfind("step_", 0) == 0 && e.path().extension() == ".ckpt")
      files.push_back(e.path());
  }
  // Equal-width step numbers: the names sort as the steps do.
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string().size() != b.filename().string().size()
               ? a.filename().string().size() > b.filename().string().size()
               : a.filename() > b.filename();
  });
  return files;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

fs::path checkpoint_folder(const fs::path& run_dir) {
  return run_dir / "checkpoints";
}

void write_checkpoint(const fs::path& run_dir, const CheckpointHeader& header,
                      const std::function<void(serial::Writer&)>& write) {
  serial::Writer w;
  w.raw(kMagic.data(), kMagic.size());
  w("format", kFormat);
  w("gannet", std::string(version()));
  w("case", header.case_hash);
  w("step", header.step);
  w("time", header.time);
  write(w);
  const std::uint64_t sum = serial::fnv1a(w.bytes());
  w.raw(&sum, sizeof sum);

  const fs::path folder = checkpoint_folder(run_dir);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw_write_error(folder, ec.value());
  write_file_durably(folder / fmt::format("step_{:09d}.ckpt", header.step), w.bytes());
  const std::vector<fs::path> files = checkpoint_files(run_dir);
  for (std::size_t k = kKept; k < files.size(); ++k) fs::remove(files[k], ec);
}

serial::Reader LoadedCheckpoint::reader() const {
  return serial::Reader(std::string_view(bytes).substr(payload, payload_end - payload),
                        file.string());
}

std::optional<LoadedCheckpoint> load_newest_checkpoint(const fs::path& run_dir) {
  for (const fs::path& file : checkpoint_files(run_dir)) {
    LoadedCheckpoint c;
    c.file = file;
    c.bytes = read_bytes(file);
    const std::size_t n = c.bytes.size();
    std::uint64_t sum = 0;
    const bool whole = n >= kMagic.size() + sizeof sum &&
                       std::string_view(c.bytes).substr(0, kMagic.size()) == kMagic &&
                       (std::memcpy(&sum, c.bytes.data() + n - sizeof sum, sizeof sum),
                        sum == serial::fnv1a(std::string_view(c.bytes).substr(0, n - sizeof sum)));
    if (!whole) {
      std::fprintf(stderr,
                   "gannet: warning: the checkpoint %s is damaged (cut short or changed); "
                   "trying the one before it\n",
                   file.string().c_str());
      continue;
    }
    serial::Reader r(
        std::string_view(c.bytes).substr(kMagic.size(), n - sizeof sum - kMagic.size()),
        file.string());
    try {
      std::uint32_t format = 0;
      std::string version;
      r("format", format);
      if (format != kFormat) r.fail(fmt::format("checkpoint format {}, not {}", format, kFormat));
      r("gannet", version);
      r("case", c.header.case_hash);
      r("step", c.header.step);
      r("time", c.header.time);
    } catch (const serial::FormatError& e) {
      throw InputError({file.string(), 0}, "", e.what(),
                       "Resume with the gannet that wrote it, or run the case again without "
                       "--resume");
    }
    c.payload = n - sizeof sum - r.left();
    c.payload_end = n - sizeof sum;
    return c;
  }
  return std::nullopt;
}

}  // namespace gannet::cases
