// The reading side of render_run (render_input.hpp): .pvd series, the case name, and the fluid
// and target VTK files, read with VTK's messages kept quiet and checked for being whole.

#include "postproc/render_input.hpp"

#include <fmt/format.h>

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"

namespace gannet::postproc {

namespace fs = std::filesystem;

namespace {

std::string xml_unescape(std::string s) {
  const std::array<std::pair<const char*, const char*>, 5> table{
      {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}}};
  for (const auto& [from, to] : table) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, std::strlen(from), to);
  }
  return s;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Collects the errors VTK reports on an object, which it would otherwise print raw.
class ErrorSink : public vtkCommand {
 public:
  static ErrorSink* New() { return new ErrorSink; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (first.empty() && data != nullptr) first = static_cast<const char*>(data);
  }
  std::string first;
};

/// VTK's own text of an error: the line after "ERROR: In <file>, line <n>", without the object's
/// address.
std::string vtk_reason(const std::string& raw) {
  std::istringstream in(raw);
  std::string line, reason;
  while (std::getline(in, line))
    if (!line.empty() && line.rfind("ERROR:", 0) != 0) {
      reason = line;
      break;
    }
  const std::size_t colon = reason.find("): ");
  if (colon != std::string::npos) reason = reason.substr(colon + 3);
  while (!reason.empty() && (reason.back() == ' ' || reason.back() == '.')) reason.pop_back();
  return reason;
}

/// Reads `file` with `reader`, VTK's messages kept quiet; throws InputError (exit 2) naming the
/// file when it is empty, cut short or not a VTK XML file of `what`.
void read_quietly(vtkXMLReader& reader, const fs::path& file, const char* what) {
  const std::string fix =
      "Re-run the case to rewrite its output (gannet run CASE --out DIR), or remove the frame's "
      "DataSet line from the .pvd";
  std::error_code ec;
  if (fs::file_size(file, ec) == 0 && !ec)
    throw InputError({file.string(), 0}, "", fmt::format("the {} file is empty (0 bytes)", what),
                     fix);
  // A whole VTK XML file ends with its closing tag; VTK reads a file cut inside its appended
  // binary data without a word, and would draw what it made of it.
  {
    std::ifstream in(file, std::ios::binary);
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    std::string tail(static_cast<std::size_t>(std::min<std::streamoff>(size, 64)), '\0');
    in.seekg(size - static_cast<std::streamoff>(tail.size()));
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    if (!in || tail.find("</VTKFile>") == std::string::npos)
      throw InputError(
          {file.string(), 0}, "",
          fmt::format("the {} file is cut short: it does not end with </VTKFile>", what), fix);
  }
  vtkNew<ErrorSink> sink;
  reader.SetFileName(file.c_str());
  reader.AddObserver(vtkCommand::ErrorEvent, sink);
  reader.GetExecutive()->AddObserver(vtkCommand::ErrorEvent, sink);
  const vtkTypeBool display = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();  // the XML parser inside reports to no observer
  const int ok = reader.GetExecutive()->Update();
  vtkObject::SetGlobalWarningDisplay(display);
  if (ok != 1 || !sink->first.empty())
    throw InputError(
        {file.string(), 0}, "",
        fmt::format("cannot read the {} file: it is cut short or damaged{}", what,
                    sink->first.empty() ? "" : " (VTK: " + vtk_reason(sink->first) + ")"),
        fix);
}

}  // namespace

std::vector<PvdEntry> read_pvd(const fs::path& pvd) {
  const std::string text = read_text(pvd);
  std::vector<PvdEntry> out;
  const std::regex dataset(R"(<DataSet\b([^>]*)>)");
  const std::regex timestep(R"(\btimestep\s*=\s*"([^"]*)\")");
  const std::regex file(R"(\bfile\s*=\s*"([^"]*)\")");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1].str();
    std::smatch t, f;
    if (!std::regex_search(attrs, f, file)) continue;
    double time = 0.0;
    if (std::regex_search(attrs, t, timestep)) {
      try {
        time = std::stod(xml_unescape(t[1].str()));
      } catch (const std::exception&) {
        throw InputError({pvd.string(), 0}, "",
                         fmt::format("timestep '{}' is not a number", t[1].str()),
                         "Re-run the case to rewrite the file");
      }
    }
    fs::path p = xml_unescape(f[1].str());
    if (p.is_relative()) p = pvd.parent_path() / p;
    out.push_back({time, p});
  }
  return out;
}

std::string read_case_name(const fs::path& toml, const std::string& fallback) {
  std::istringstream in(read_text(toml));
  std::string line;
  bool in_case = false;
  const std::regex name_re(R"(^\s*name\s*=\s*"([^"]*)\")");
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '[') {
      in_case = line.compare(first, 6, "[case]") == 0;
      continue;
    }
    std::smatch m;
    if (in_case && std::regex_search(line, m, name_re)) return m[1].str();
  }
  return fallback;
}

const char* field_array(RenderField f) {
  switch (f) {
    case RenderField::kPressure:
      return "pressure";
    case RenderField::kVelocity:
      return "velocity";
    case RenderField::kFragment:
      return "fragment";
  }
  return "pressure";
}

FluidData read_fluid(const fs::path& file, RenderField field) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  read_quietly(*reader, file, "fluid");
  FluidData d;
  d.grid = reader->GetOutput();
  const std::string fix = "Re-run the case to rewrite its output, or pick another run folder";
  if (d.grid == nullptr)
    throw InputError({file.string(), 0}, "", "cannot read the fluid file", fix);
  const vtkIdType n = d.grid->GetNumberOfPoints();
  if (n == 0) return d;
  vtkPointData* pd = d.grid->GetPointData();
  vtkDataArray* fragment = pd->GetArray("fragment");
  vtkDataArray* id = pd->GetArray("id");  // absent from files older than the particle ids
  vtkDataArray* a = field == RenderField::kFragment ? fragment : pd->GetArray(field_array(field));
  if (a == nullptr || fragment == nullptr)
    throw InputError(
        {file.string(), 0}, "",
        fmt::format("the fluid file has no point array '{}'", a ? "fragment" : field_array(field)),
        fix);
  d.particle.resize(static_cast<std::size_t>(n));
  d.fragment.resize(static_cast<std::size_t>(n));
  if (field != RenderField::kFragment) d.value.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.fragment[k] = static_cast<int>(fragment->GetTuple1(i));
    d.particle[k] = id ? id->GetTuple1(i) >= 0.0 : d.fragment[k] >= 0;
    if (field == RenderField::kPressure) d.value[k] = a->GetComponent(i, 0);
    if (field == RenderField::kVelocity) {
      double m2 = 0.0;
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
        m2 += a->GetComponent(i, c) * a->GetComponent(i, c);
      d.value[k] = std::sqrt(m2);
    }
  }
  return d;
}

vtkSmartPointer<vtkPolyData> read_targets(const fs::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  read_quietly(*reader, file, "targets");
  vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
  if (poly == nullptr)
    throw InputError({file.string(), 0}, "", "cannot read the targets file",
                     "Re-run the case to rewrite its output");
  return poly;
}

}  // namespace gannet::postproc
