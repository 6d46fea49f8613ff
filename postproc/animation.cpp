#include "postproc/animation.hpp"

#include <fmt/format.h>

#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "common/subprocess.hpp"

namespace gannet::postproc {

namespace fs = std::filesystem;

namespace {

/// Runs `argv` (argv[0] a full path) with stdin from /dev/null and waits for it; returns its exit
/// status, or -1 when it did not exit normally. Throws SubprocessError when it cannot be started.
int run_program(const std::vector<std::string>& argv) {
  SpawnOptions io;
  io.in = Redirect::null();
  return spawn(argv, io).wait().exit_code;
}

}  // namespace

fs::path frame_file(const fs::path& dir, std::size_t k) {
  return dir / fmt::format("frame_{:05d}.png", k);
}

fs::path write_animation(const fs::path& out_dir, std::size_t frames) {
  if (const std::string ffmpeg = find_on_path("ffmpeg"); !ffmpeg.empty()) {
    const fs::path mp4 = out_dir / "animation.mp4";
    try {
      write_atomically_with(mp4, [&](const fs::path& tmp) {
        const int rc = run_program({ffmpeg,
                                    "-y",
                                    "-loglevel",
                                    "error",
                                    "-nostdin",
                                    "-framerate",
                                    "25",
                                    "-i",
                                    (out_dir / "frame_%05d.png").string(),
                                    "-frames:v",
                                    std::to_string(frames),
                                    "-c:v",
                                    "libx264",
                                    "-pix_fmt",
                                    "yuv420p",
                                    "-r",
                                    "25",
                                    "-f",
                                    "mp4",
                                    "-movflags",
                                    "+faststart",
                                    tmp.string()});
        if (rc != 0) throw std::runtime_error(fmt::format("ffmpeg exited with status {}", rc));
      });
      return mp4;
    } catch (const std::exception& e) {
      std::cerr << fmt::format("gannet: warning: no animation.mp4: {}; the frames are in {}\n",
                               e.what(), out_dir.string());
    }
  } else if (const std::string convert = find_on_path("convert"); !convert.empty()) {
    const fs::path gif = out_dir / "animation.gif";
    try {
      write_atomically_with(gif, [&](const fs::path& tmp) {
        std::vector<std::string> args{convert, "-delay", "4", "-loop", "0"};
        for (std::size_t k = 0; k < frames; ++k) args.push_back(frame_file(out_dir, k).string());
        args.push_back("gif:" + tmp.string());
        const int rc = run_program(args);
        if (rc != 0 || !fs::is_regular_file(tmp))
          throw std::runtime_error(fmt::format("convert exited with status {}", rc));
      });
      std::cerr << "gannet: ffmpeg is not installed, so the animation is a GIF; for an MP4: "
                   "apt-get install ffmpeg\n";
      return gif;
    } catch (const std::exception& e) {
      std::cerr << fmt::format(
          "gannet: warning: no animation: {}. For an MP4, install ffmpeg: apt-get install ffmpeg\n",
          e.what());
    }
  } else {
    std::cerr
        << "gannet: no animation written: neither ffmpeg nor ImageMagick's convert is on PATH. "
           "Install it with: apt-get install ffmpeg\n";
  }
  return {};
}

}  // namespace gannet::postproc
