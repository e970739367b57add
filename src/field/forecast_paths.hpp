// Forecast file names: local paths, and OPeNDAP URLs that NetCDF-C opens itself.
#pragma once

#include <string>

namespace auvplan::field {

/// True for "http://..." and "https://..." (OPeNDAP, opened by NetCDF-C's DAP
/// client; the server must be reachable) and for NetCDF-C's "[mode]http..." forms.
[[nodiscard]] bool is_remote_forecast(const std::string& path) noexcept;

/// A mission's <file path>: URLs as they are; relative local paths against
/// `base_folder` (the mission file's folder), normalised.
[[nodiscard]] std::string resolve_forecast_path(const std::string& base_folder, const std::string& path);

}  // namespace auvplan::field
