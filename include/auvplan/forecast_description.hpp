// What `auvplan field` tells a pilot about forecast files (docs/netcdf.md).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace auvplan {

/// The description of the NetCDF files of one forecast (joined along time):
/// the text `auvplan field` prints, and its JSON document (`--json`, indented
/// by `indent`, no trailing newline). `variables` maps roles (u v lon lat x y
/// depth time mask angle h zeta) to variable names. Throws InputError.
[[nodiscard]] std::string forecast_description_text(const std::vector<std::string>& files,
                                                    const std::map<std::string, std::string>& variables = {});
[[nodiscard]] std::string forecast_description_json(const std::vector<std::string>& files,
                                                    const std::map<std::string, std::string>& variables = {},
                                                    int indent = 2);

}  // namespace auvplan
