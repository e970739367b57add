// The description of forecast files, as text and JSON (include/auvplan/forecast_description.hpp).
#include "auvplan/forecast_description.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "auvplan/geo.hpp"
#include "field/netcdf_field.hpp"

namespace auvplan {
namespace {

nlohmann::json description_json(const field::NetcdfDescription& d) {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j;
  j["files"] = d.files;
  j["variables"] = d.variables;
  j["grid_type"] = d.grid_type;
  j["nx"] = d.nx;
  j["ny"] = d.ny;
  j["lon_range"] = {number(d.lon_min), number(d.lon_max)};
  j["lat_range"] = {number(d.lat_min), number(d.lat_max)};
  j["records"] = d.records;
  if (d.records > 0) {
    j["time_begin_utc"] = format_iso8601_utc(d.time_begin_epoch);
    j["time_end_utc"] = format_iso8601_utc(d.time_end_epoch);
    j["time_begin_epoch"] = d.time_begin_epoch;
    j["time_end_epoch"] = d.time_end_epoch;
  } else {
    j["time_begin_utc"] = nullptr;
    j["time_end_utc"] = nullptr;
  }
  j["vertical"] = d.vertical;
  j["levels"] = d.levels;
  j["land_fraction"] = d.land_fraction;
  j["surface_speed"] = {{"min", number(d.surface_speed_min)}, {"mean", number(d.surface_speed_mean)},
                        {"max", number(d.surface_speed_max)}};
  j["speed"] = {{"min", number(d.speed_min)}, {"mean", number(d.speed_mean)}, {"max", number(d.speed_max)}};
  return j;
}

}  // namespace

std::string forecast_description_text(const std::vector<std::string>& files,
                                      const std::map<std::string, std::string>& variables) {
  return field::describe_netcdf(files, variables).text;
}

std::string forecast_description_json(const std::vector<std::string>& files,
                                      const std::map<std::string, std::string>& variables, int indent) {
  return description_json(field::describe_netcdf(files, variables)).dump(indent);
}

}  // namespace auvplan
