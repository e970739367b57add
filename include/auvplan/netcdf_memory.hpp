// Forecasts held in memory: a NetCDF dataset built from arrays (e.g. an xarray
// Dataset handed over by the Python module) that the NetCDF reader opens as it
// opens a file, with the same CF/ROMS/HYCOM detection, and no file on disk.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace auvplan {

/// An attribute: text, or numbers.
using MemoryAttribute = std::variant<std::string, std::vector<double>>;

/// One variable: its dimensions (storage order) and values (row-major, NaN
/// where missing), stored as doubles; attributes as a NetCDF file has them
/// (units, standard_name, positive, formula_terms, ...). Times must carry CF
/// units ("seconds since 1970-01-01T00:00:00Z").
struct MemoryVariable {
  std::string name;
  std::vector<std::string> dims;
  std::vector<double> values;
  std::vector<std::pair<std::string, MemoryAttribute>> attributes;
};

struct MemoryDataset {
  std::vector<std::pair<std::string, std::size_t>> dims;  // name, length
  std::vector<MemoryVariable> variables;
  std::vector<std::pair<std::string, MemoryAttribute>> attributes;  // global
};

/// A NetCDF image in memory, registered under a name "memory:LABEL-N" for as
/// long as the object lives: that name goes where a forecast file's path goes
/// (CurrentConfig::files, forecast_description_json) and names it in messages.
class NetcdfMemoryImage {
 public:
  /// Builds the image (NetCDF-C's in-memory API). Throws InputError naming the
  /// variable or dimension that does not fit (`label` names the dataset).
  NetcdfMemoryImage(const MemoryDataset& dataset, const std::string& label);
  ~NetcdfMemoryImage();
  NetcdfMemoryImage(const NetcdfMemoryImage&) = delete;
  NetcdfMemoryImage& operator=(const NetcdfMemoryImage&) = delete;

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] std::size_t size_bytes() const noexcept;

 private:
  std::string name_;
  std::shared_ptr<const std::vector<unsigned char>> bytes_;
};

/// The bytes registered under `name`, or null (used by the reader).
[[nodiscard]] std::shared_ptr<const std::vector<unsigned char>> find_memory_image(const std::string& name);

}  // namespace auvplan
