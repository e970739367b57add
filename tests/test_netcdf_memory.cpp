// In-memory NetCDF datasets (include/auvplan/netcdf_memory.hpp): read by the
// same reader and detection as files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "auvplan/error.hpp"
#include "auvplan/forecast_description.hpp"
#include "auvplan/netcdf_memory.hpp"

namespace {

using namespace auvplan;

// A CF lon/lat forecast: u = 0.1 * (i + 1) m/s east, v = 0, two records a day apart.
MemoryDataset small_forecast() {
  MemoryDataset d;
  d.dims = {{"time", 2}, {"lat", 4}, {"lon", 5}};
  d.variables.push_back({"lon", {"lon"}, {4.0, 4.5, 5.0, 5.5, 6.0},
                         {{"standard_name", std::string("longitude")}, {"units", std::string("degrees_east")}}});
  d.variables.push_back({"lat", {"lat"}, {60.0, 60.5, 61.0, 61.5},
                         {{"standard_name", std::string("latitude")}, {"units", std::string("degrees_north")}}});
  d.variables.push_back({"time", {"time"}, {1588291200.0, 1588377600.0},
                         {{"standard_name", std::string("time")},
                          {"units", std::string("seconds since 1970-01-01T00:00:00Z")}}});
  std::vector<double> u;
  for (int t = 0; t < 2; ++t)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) u.push_back(0.1 * (i + 1));
  d.variables.push_back({"uo", {"time", "lat", "lon"}, u,
                         {{"standard_name", std::string("eastward_sea_water_velocity")},
                          {"units", std::string("m s-1")}}});
  d.variables.push_back({"vo", {"time", "lat", "lon"}, std::vector<double>(u.size(), 0.0),
                         {{"standard_name", std::string("northward_sea_water_velocity")},
                          {"units", std::string("m s-1")}}});
  return d;
}

TEST(NetcdfMemory, ReadLikeAFile) {
  const NetcdfMemoryImage image(small_forecast(), "test");
  EXPECT_EQ(image.name().rfind("memory:test-", 0), 0u);
  EXPECT_GT(image.size_bytes(), 0u);
  const auto j = nlohmann::json::parse(forecast_description_json({image.name()}));
  EXPECT_EQ(j["files"][0], image.name());
  EXPECT_EQ(j["nx"], 5);
  EXPECT_EQ(j["ny"], 4);
  EXPECT_EQ(j["records"], 2);
  EXPECT_EQ(j["time_begin_utc"], "2020-05-01T00:00:00Z");
  EXPECT_EQ(j["time_end_utc"], "2020-05-02T00:00:00Z");
  EXPECT_DOUBLE_EQ(j["surface_speed"]["max"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["surface_speed"]["min"].get<double>(), 0.1);
}

TEST(NetcdfMemory, GoneWithTheImage) {
  std::string name;
  {
    const NetcdfMemoryImage image(small_forecast(), "gone");
    name = image.name();
    EXPECT_NE(find_memory_image(name), nullptr);
  }
  EXPECT_EQ(find_memory_image(name), nullptr);
  EXPECT_THROW((void)forecast_description_json({name}), InputError);
}

TEST(NetcdfMemory, BadShapesNameTheVariable) {
  MemoryDataset d = small_forecast();
  d.variables.back().values.pop_back();
  try {
    const NetcdfMemoryImage image(d, "bad");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("variable 'vo'"), std::string::npos) << e.what();
  }
  d = small_forecast();
  d.variables.back().dims = {"time", "lat", "longitude"};
  EXPECT_THROW(NetcdfMemoryImage(d, "bad"), InputError);
}

}  // namespace
