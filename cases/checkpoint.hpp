#pragma once
// A run's checkpoint files (README, "Restart"; docs/design.md, "Checkpoints"): what a run needs to
// go on from the end of a step, in RUN_DIR/checkpoints/step_NNNNNNNNN.ckpt. Each is written
// durably (write, fsync, rename), the last two are kept, and a checksum at the end tells a
// whole file from a damaged one, so that a kill or a crash mid-write leaves the one before.
//
// A file is the text line "gannet checkpoint", then in binary (common/serial.hpp): the format,
// gannet's version, the hash of the case.resolved.toml it belongs to, the step and time, the
// payload (the simulation's state, then the outputs' state), and the FNV-1a hash of all of it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "common/serial.hpp"

namespace gannet::cases {

/// What a checkpoint says about itself.
struct CheckpointHeader {
  std::uint64_t case_hash = 0;  ///< serial::fnv1a of the run's case.resolved.toml
  long step = 0;                ///< the steps taken
  double time = 0.0;            ///< the simulated time reached, s
};

/// The folder of a run's checkpoints.
std::filesystem::path checkpoint_folder(const std::filesystem::path& run_dir);

/// Writes a checkpoint of `header` and the payload that `write` puts into the Writer, durably,
/// then removes all but the newest two. Throws EnvironmentError.
void write_checkpoint(const std::filesystem::path& run_dir, const CheckpointHeader& header,
                      const std::function<void(serial::Writer&)>& write);

/// A checkpoint read back: its header, and its bytes, from which `reader()` reads the payload.
struct LoadedCheckpoint {
  std::filesystem::path file;
  CheckpointHeader header;
  std::string bytes;        ///< the whole file
  std::size_t payload = 0;  ///< where the payload starts in bytes
  std::size_t payload_end = 0;
  /// A reader of the payload. @pre `bytes` lives as long as it.
  serial::Reader reader() const;
};

/// The newest whole checkpoint of the run, skipping (with a warning on stderr) damaged ones;
/// nullopt when there is none. Throws InputError when one is whole but of another format.
std::optional<LoadedCheckpoint> load_newest_checkpoint(const std::filesystem::path& run_dir);

}  // namespace gannet::cases
