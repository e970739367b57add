#include "field/forecast_paths.hpp"

#include <filesystem>

namespace auvplan::field {

bool is_remote_forecast(const std::string& path) noexcept {
  std::size_t i = 0;
  // NetCDF-C accepts a "[mode=...]" prefix before the URL.
  while (i < path.size() && path[i] == '[') {
    const std::size_t end = path.find(']', i);
    if (end == std::string::npos) return false;
    i = end + 1;
  }
  return path.compare(i, 7, "http://") == 0 || path.compare(i, 8, "https://") == 0;
}

std::string resolve_forecast_path(const std::string& base_folder, const std::string& path) {
  if (is_remote_forecast(path)) return path;
  const std::filesystem::path p(path);
  return (p.is_absolute() ? p : std::filesystem::path(base_folder) / p).lexically_normal().string();
}

}  // namespace auvplan::field
