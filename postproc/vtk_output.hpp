#pragma once
// VTK XML output of the fluid (.vtu) and the targets (.vtp), and the ParaView time series (.pvd)
// that lists them. Plain arrays in, files out: no VTK type appears here.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace gannet::serial {
class Writer;
class Reader;
}  // namespace gannet::serial

namespace gannet::postproc {

/// One fluid state, as views on the caller's arrays; one entry per node, node count = x.size().
struct FluidFrame {
  std::span<const double> x, y;                ///< node positions, m
  std::span<const double> vx, vy;              ///< node velocities, m/s
  std::span<const double> p;                   ///< node pressures, Pa
  std::span<const std::uint8_t> free_surface;  ///< nonzero on a free-surface node
  std::span<const int> fragment;               ///< stable fragment id of each node, -1 for none
  std::span<const int> triangles;              ///< 3 node indices per triangle, in [0, x.size())
  std::span<const std::int64_t> id;            ///< persistent particle id, -1 for a wall node
};

/// Writes `frame` to `path` (.vtu, binary appended, zlib) atomically: points (x, y, 0), triangle
/// cells, point data "velocity" (vx, vy, 0) m/s, "pressure" Pa, "free_surface" 0/1, "fragment"
/// and "id".
/// Throws std::invalid_argument naming the array on a size or index mismatch, and
/// std::runtime_error naming the path when the file cannot be written.
void write_fluid_vtu(const std::filesystem::path& path, const FluidFrame& frame);

/// One target outline for output.
struct Polyline {
  std::string name;            ///< the target's name
  std::vector<double> x, y;    ///< node positions, m, in order along the outline
  bool closed = false;         ///< true when the last node joins the first
  std::vector<double> fx, fy;  ///< nodal force of the fluid, N/m; both empty when unknown
};

/// Writes `lines` to `path` (.vtp) atomically: one poly-line cell per entry, with cell data
/// "target" (its index in `lines`) and "name"; point data "force" (fx, fy, 0) N/m when any entry
/// has forces (NaN at the nodes of entries without). Throws std::invalid_argument naming the
/// entry on a size mismatch or fewer than 2 nodes, std::runtime_error naming the path on I/O.
void write_polylines_vtp(const std::filesystem::path& path, const std::vector<Polyline>& lines);

/// A ParaView collection (.pvd): the time series of one kind of output file.
class PvdSeries {
 public:
  /// Appends the file written for time_s, s (finite), named relative to the .pvd's folder;
  /// throws std::invalid_argument otherwise.
  void add(double time_s, const std::string& relative_file);
  /// Writes the collection XML to `path` atomically; throws std::runtime_error naming it.
  void write(const std::filesystem::path& path) const;
  /// The number of entries added.
  std::size_t size() const { return entries_.size(); }
  /// Its entries, into and out of a run's checkpoint (common/serial.hpp).
  void write_state(serial::Writer& out) const;
  void read_state(serial::Reader& in);

 private:
  struct Entry {
    double time_s;
    std::string file;
  };
  std::vector<Entry> entries_;
};

}  // namespace gannet::postproc
