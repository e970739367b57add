// In-memory NetCDF forecasts (include/auvplan/netcdf_memory.hpp): written with
// nc_create_mem / nc_close_memio, read back by nc_open_mem in nc::File.
#include "auvplan/netcdf_memory.hpp"

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>

#include <netcdf.h>
#include <netcdf_mem.h>

#include "auvplan/error.hpp"

namespace auvplan {
namespace {

std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<const std::vector<unsigned char>>>& registry() {
  static std::map<std::string, std::shared_ptr<const std::vector<unsigned char>>> images;
  return images;
}
std::atomic<unsigned> next_image{1};

void check(int status, const std::string& label, const std::string& what) {
  if (status != NC_NOERR) throw InputError(label + ": " + what + " (" + nc_strerror(status) + ")");
}

void put_attribute(int ncid, int varid, const std::string& name, const MemoryAttribute& value,
                   const std::string& where) {
  if (const auto* text = std::get_if<std::string>(&value)) {
    check(nc_put_att_text(ncid, varid, name.c_str(), text->size(), text->data()), where,
          "attribute '" + name + "' cannot be stored");
  } else {
    const auto& numbers = std::get<std::vector<double>>(value);
    check(nc_put_att_double(ncid, varid, name.c_str(), NC_DOUBLE, numbers.size(), numbers.data()), where,
          "attribute '" + name + "' cannot be stored");
  }
}

}  // namespace

NetcdfMemoryImage::NetcdfMemoryImage(const MemoryDataset& dataset, const std::string& label) {
  name_ = "memory:" + label + "-" + std::to_string(next_image.fetch_add(1));
  int ncid = -1;
  // 64-bit offset classic format: every value is a double, no HDF5 needed.
  check(nc_create_mem(name_.c_str(), NC_64BIT_OFFSET, 1 << 16, &ncid), label, "cannot create an in-memory dataset");
  NC_memio memio{};
  try {
    std::map<std::string, int> dim_ids;
    for (const auto& [dim, length] : dataset.dims) {
      int id = -1;
      check(nc_def_dim(ncid, dim.c_str(), length, &id), label, "dimension '" + dim + "' cannot be stored");
      dim_ids[dim] = id;
    }
    std::vector<int> var_ids;
    for (const MemoryVariable& v : dataset.variables) {
      const std::string where = label + ": variable '" + v.name + "'";
      std::vector<int> dims;
      std::size_t size = 1;
      for (const std::string& d : v.dims) {
        const auto it = dim_ids.find(d);
        if (it == dim_ids.end()) throw InputError(where + ": unknown dimension '" + d + "'");
        dims.push_back(it->second);
        for (const auto& [name, length] : dataset.dims) {
          if (name == d) size *= length;
        }
      }
      if (size != v.values.size()) {
        throw InputError(where + ": " + std::to_string(v.values.size()) + " values for " + std::to_string(size) +
                         " elements of its dimensions");
      }
      int id = -1;
      check(nc_def_var(ncid, v.name.c_str(), NC_DOUBLE, static_cast<int>(dims.size()), dims.data(), &id), where,
            "cannot be stored");
      for (const auto& [name, value] : v.attributes) put_attribute(ncid, id, name, value, where);
      var_ids.push_back(id);
    }
    for (const auto& [name, value] : dataset.attributes) put_attribute(ncid, NC_GLOBAL, name, value, label);
    check(nc_enddef(ncid), label, "cannot be stored");
    for (std::size_t i = 0; i < dataset.variables.size(); ++i) {
      const MemoryVariable& v = dataset.variables[i];
      if (v.values.empty()) continue;
      check(nc_put_var_double(ncid, var_ids[i], v.values.data()), label + ": variable '" + v.name + "'",
            "cannot be stored");
    }
  } catch (...) {
    nc_abort(ncid);
    throw;
  }
  check(nc_close_memio(ncid, &memio), label, "cannot be stored");
  const auto* first = static_cast<const unsigned char*>(memio.memory);
  bytes_ = std::make_shared<const std::vector<unsigned char>>(first, first + memio.size);
  std::free(memio.memory);
  const std::lock_guard<std::mutex> lock(registry_mutex);
  registry()[name_] = bytes_;
}

NetcdfMemoryImage::~NetcdfMemoryImage() {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  registry().erase(name_);
}

std::size_t NetcdfMemoryImage::size_bytes() const noexcept { return bytes_->size(); }

std::shared_ptr<const std::vector<unsigned char>> find_memory_image(const std::string& name) {
  if (name.rfind("memory:", 0) != 0) return nullptr;
  const std::lock_guard<std::mutex> lock(registry_mutex);
  const auto it = registry().find(name);
  return it == registry().end() ? nullptr : it->second;
}

}  // namespace auvplan
