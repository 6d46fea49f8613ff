// PvdSeries (declared in vtk_output.hpp): VTK 9.1 has no .pvd writer in C++, so the small
// collection XML is written here.

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

#include "common/serial.hpp"
#include "postproc/output_file.hpp"
#include "postproc/vtk_output.hpp"

namespace gannet::postproc {

namespace {
std::string xml_attribute(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
}  // namespace

void PvdSeries::add(double time_s, const std::string& relative_file) {
  if (!std::isfinite(time_s)) {
    throw std::invalid_argument(
        fmt::format("pvd: time {} s of '{}' is not finite", time_s, relative_file));
  }
  if (relative_file.empty()) throw std::invalid_argument("pvd: empty file name");
  entries_.push_back({time_s, relative_file});
}

void PvdSeries::write(const std::filesystem::path& path) const {
  fmt::memory_buffer out;
  auto to = std::back_inserter(out);
  fmt::format_to(to,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n");
  for (const auto& e : entries_) {
    // "{}" is the shortest text that reads back to the same double.
    fmt::format_to(to, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   e.time_s, xml_attribute(e.file));
  }
  fmt::format_to(to, "  </Collection>\n</VTKFile>\n");
  detail::write_text(path, fmt::to_string(out));
}

void PvdSeries::write_state(serial::Writer& out) const {
  out("entries", static_cast<std::uint64_t>(entries_.size()));
  for (const Entry& e : entries_) out("time", e.time_s), out("file", e.file);
}

void PvdSeries::read_state(serial::Reader& in) {
  std::uint64_t count = 0;
  in("entries", count);
  if (count > in.left()) in.fail("a .pvd series longer than the checkpoint");
  entries_.assign(static_cast<std::size_t>(count), {});
  for (Entry& e : entries_) in("time", e.time_s), in("file", e.file);
}

}  // namespace gannet::postproc
