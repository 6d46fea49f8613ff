#pragma once
// What a run writes into its output folder (README, "The outputs"), for runner.cpp: history.csv,
// fragments.csv, the VTK frames and their .pvd series, the line probes' profiles, and their part
// of a checkpoint. Internal to gannet_cases.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "cases/case_def.hpp"
#include "common/append_file.hpp"
#include "common/serial.hpp"
#include "common/vec2.hpp"
#include "coupling/simulation.hpp"
#include "postproc/fragment_tracker.hpp"
#include "postproc/history.hpp"
#include "postproc/vtk_output.hpp"

namespace gannet::cases {

/// A probe resolved to wall-node indices of the fluid's wall arrays. Its only state is a line
/// probe's next time, which the checkpoints hold; a point or front probe reads the step's
/// loads or mesh afresh at every row.
struct ResolvedProbe {
  const ProbeDef* def;
  std::size_t node = 0;             ///< point and front probe: the wall node nearest `at`
  std::size_t first = 0, last = 0;  ///< the target's nodes [first, last)
  bool closed = false;              ///< the target's last node joins its first
  std::size_t next_time = 0;        ///< line probe: index of the next time to write
};
static_assert(serial::field_count<ResolvedProbe>() == 6,
              "a member of ResolvedProbe that changes during a run must go into "
              "RunOutput::write_state and resume: list it there, then here");

/// Everything a run writes into its output folder (README, "The outputs"). history.csv grows by a
/// row at every step and fragments.csv by the rows of each frame; the rest is written atomically.
class RunOutput {
 public:
  /// Creates dir/vtk and dir/profiles, and resolves the case's probes on the built simulation.
  /// An empty dir writes nothing: the rows are only kept in memory, when keep_rows() asks.
  RunOutput(const CaseDef& def, const coupling::Simulation& sim, std::filesystem::path dir);

  /// Keeps history.csv's rows in memory as well, from the next record() on (rows()).
  void keep_rows(bool keep) { keep_rows_ = keep; }
  /// The rows kept so far, under history.csv's columns.
  const postproc::History& rows() const { return history_; }

  /// A new run: the files from their headers, row 0 and frame 0 of the initial state.
  void start();

  /// Everything the next steps' outputs depend on, into a checkpoint: the files' lengths and
  /// hashes, the frame count and schedule, the .pvd series, the probes' next times, the fragment
  /// tracker and the run's counters. Makes the appended files durable first.
  void write_state(serial::Writer& out);

  /// A resumed run: what write_state() wrote. Cuts history.csv and fragments.csv back to their
  /// checkpointed length, and removes the frames and profiles written after it, which the
  /// resumed run writes again.
  void resume(serial::Reader& in);

  /// Appends the history row of the current state; writes due line profiles.
  void record(const coupling::StepReport& r);

  /// Whether the step just recorded ends at a frame time: the last step, or a multiple of
  /// output.vtk_interval (to within half the step). Moves the schedule past it.
  bool frame_due(const coupling::StepReport& r, bool last);

  /// Writes a VTK frame, fragments.csv rows and history.csv.
  void write_frame();

  /// Particles put back across a wall so far (penetration recovery).
  std::size_t penetrations() const { return penetrations_; }
  /// Halvings of dt over the run (failed attempts that were retried).
  long retries() const { return retries_; }
  /// Linear solves that FGMRES handed to UMFPACK over the run.
  long linear_fallbacks() const { return linear_fallbacks_; }

 private:
  void resolve_probes();

  /// A front probe's position, m: of the unbroken run of wet wall nodes (vertices of the
  /// mesh's triangles) of its target that holds its node, the end farther from that node along
  /// the target (the forward end, towards the target's last node, on a tie); the node itself
  /// when it is dry. On a closed target the run may pass from the last node to the first, and
  /// when the whole outline is wet the front is the node halfway round from its node.
  Vec2 wet_front(const ResolvedProbe& probe) const;

  void write_profile(const ResolvedProbe& probe, double time);

  /// The stable id of each fragment of the current mesh (FragmentTracker).
  std::vector<int> stable_fragment_ids();

  /// Fragment statistics of the current state: t,id,particles,area,cx,cy,vx,vy, with the stable
  /// ids of stable_fragment_ids().
  void append_fragments(const std::vector<int>& stable);

  const CaseDef& def_;
  const coupling::Simulation& sim_;
  std::filesystem::path dir_;
  postproc::History history_;  ///< the columns, and the rows when keep_rows_
  bool writes_ = true;         ///< dir_ is not empty: the files are written
  bool keep_rows_ = false;     ///< the rows are added to history_
  AppendFile history_file_, fragments_file_;
  postproc::PvdSeries fluid_series_, target_series_;
  std::vector<ResolvedProbe> probes_;
  postproc::FragmentTracker tracker_;
  int frames_ = 0;
  double next_frame_ = 0.0;       ///< the time of the next VTK frame, s
  std::size_t penetrations_ = 0;  ///< particles put back across a wall, whole run
  long retries_ = 0;              ///< halvings of dt, whole run
  long linear_fallbacks_ = 0;     ///< FGMRES solves handed to UMFPACK, whole run
};

}  // namespace gannet::cases
