#include "output_folder.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace cinemesh::cli {

void prepare_output_folder(const std::filesystem::path& out, bool force) {
  const std::string named = "--out " + out.string();
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(out, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
    throw std::invalid_argument(named + ": not a folder");
  }
  if (std::filesystem::is_directory(status) && !force && !std::filesystem::is_empty(out, error)) {
    throw std::invalid_argument(named + ": holds files already (an earlier flight's?): give another folder, or --force "
                                "to write into it (files of the same name are replaced)");
  }
  std::filesystem::create_directories(out, error);
  if (error) throw std::invalid_argument(named + ": cannot make the folder: " + error.message());
  // Writable: a file made and removed now, not an error after the flight.
  const std::filesystem::path probe = out / ".cinemesh-write-check";
  if (!std::ofstream(probe).put('\n').flush()) throw std::invalid_argument(named + ": cannot write into the folder");
  std::filesystem::remove(probe, error);
}

std::string present_in(const std::filesystem::path& out, std::initializer_list<const char*> names) {
  std::string list;
  for (const char* entry : names) {
    const std::string name(entry);
    const bool folder = !name.empty() && name.back() == '/';
    std::error_code error;
    const std::filesystem::path path = out / (folder ? name.substr(0, name.size() - 1) : name);
    if (folder ? !std::filesystem::is_directory(path, error) : !std::filesystem::is_regular_file(path, error)) continue;
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

}  // namespace cinemesh::cli
