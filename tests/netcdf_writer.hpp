// A small NetCDF-C writer for the synthetic files the NetCDF tests write
// themselves (the schema-step tests and the CROCO-like files).
#pragma once

#include <netcdf.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace auvplan::testing {

inline void nc_require(int status, const std::string& what) {
  if (status != NC_NOERR) throw std::runtime_error(what + ": " + nc_strerror(status));
}

/// Define everything first (dim, var, att), then end_definitions() and put().
/// An empty variable name in att() means a global attribute.
class NcFile {
 public:
  explicit NcFile(const std::string& path) : path_(path) {
    nc_require(nc_create(path.c_str(), NC_CLOBBER | NC_64BIT_OFFSET, &id_), "create " + path);
  }
  ~NcFile() {
    if (id_ >= 0) nc_close(id_);
  }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  void dim(const std::string& name, std::size_t length) {
    int d = 0;
    nc_require(nc_def_dim(id_, name.c_str(), length, &d), "dimension " + name);
  }
  void var(const std::string& name, const std::vector<std::string>& dims,
           const std::vector<std::pair<std::string, std::string>>& attributes = {}, nc_type type = NC_DOUBLE) {
    std::vector<int> ids;
    for (const std::string& d : dims) {
      int id = 0;
      nc_require(nc_inq_dimid(id_, d.c_str(), &id), "dimension " + d);
      ids.push_back(id);
    }
    int v = 0;
    nc_require(nc_def_var(id_, name.c_str(), type, static_cast<int>(ids.size()), ids.data(), &v), "variable " + name);
    for (const auto& [key, text] : attributes) att(name, key, text);
  }
  void att(const std::string& var, const std::string& key, const std::string& text) {
    nc_require(nc_put_att_text(id_, vid(var), key.c_str(), text.size(), text.c_str()), "attribute " + key);
  }
  void att(const std::string& var, const std::string& key, const std::vector<double>& values) {
    nc_require(nc_put_att_double(id_, vid(var), key.c_str(), NC_DOUBLE, values.size(), values.data()),
               "attribute " + key);
  }
  void end_definitions() { nc_require(nc_enddef(id_), "enddef " + path_); }
  /// Writes all of `name` (converted to its type).
  void put(const std::string& name, const std::vector<double>& values) {
    nc_require(nc_put_var_double(id_, vid(name), values.data()), "put " + name);
  }
  void close() {
    if (id_ >= 0) nc_require(nc_close(id_), "close " + path_);
    id_ = -1;
  }

 private:
  int vid(const std::string& name) const {
    if (name.empty()) return NC_GLOBAL;
    int v = 0;
    nc_require(nc_inq_varid(id_, name.c_str(), &v), "variable " + name);
    return v;
  }
  std::string path_;
  int id_ = -1;
};

}  // namespace auvplan::testing
