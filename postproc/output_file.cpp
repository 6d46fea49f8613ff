#include "postproc/output_file.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string_view>
#include <system_error>

#include "common/atomic_file.hpp"
#include "common/error.hpp"

namespace gannet::postproc::detail {

namespace {
// Rethrows the current std::runtime_error as is when it names `path`, else with `path` prefixed,
// of the same kind (an EnvironmentError stays one).
[[noreturn]] void rethrow_naming(const std::filesystem::path& path, const std::runtime_error& e) {
  if (std::string_view(e.what()).find(path.string()) != std::string_view::npos) throw;
  const std::string message = fmt::format("cannot write '{}': {}", path.string(), e.what());
  if (dynamic_cast<const EnvironmentError*>(&e) != nullptr) throw EnvironmentError(message);
  throw std::runtime_error(message);
}
}  // namespace

void require_folder_of(const std::filesystem::path& path) {
  const auto folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw std::runtime_error(fmt::format("cannot write '{}': the folder '{}' does not exist",
                                         path.string(), folder.string()));
  }
}

void write_text(const std::filesystem::path& path, const std::string& content) {
  require_folder_of(path);
  try {
    write_file_atomically(path, content);
  } catch (const std::runtime_error& e) {
    rethrow_naming(path, e);
  }
}

void write_with(const std::filesystem::path& path,
                const std::function<void(const std::filesystem::path& tmp)>& write) {
  require_folder_of(path);
  try {
    write_atomically_with(path, [&](const std::filesystem::path& tmp) {
      try {
        write(tmp);
      } catch (...) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(tmp, ec)) std::filesystem::remove(tmp, ec);
        throw;
      }
    });
  } catch (const std::runtime_error& e) {
    rethrow_naming(path, e);
  }
}

}  // namespace gannet::postproc::detail
