#include "field/netcdf_reader.hpp"

#include <netcdf.h>
#include <netcdf_mem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/netcdf_memory.hpp"
#include "field/netcdf/detect.hpp"
#include "field/netcdf_header_check.hpp"
#include "field/forecast_paths.hpp"
#include "field/roms_vertical.hpp"

namespace auvplan::field::nc {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

using detect::length_unit_metres;
using detect::lower;
using detect::trim;

std::string nc_message(int status) { return nc_strerror(status); }

// ---- classic-format header (CDF-1, CDF-2, CDF-5) for the truncation check ----

class HeaderReader {
 public:
  HeaderReader(std::ifstream& in, std::uint64_t file_size) : in_(in), file_size_(file_size) {}

  bool ok() const { return ok_; }
  std::uint64_t u32() { return get(4); }
  std::uint64_t u64() { return get(8); }
  void skip(std::uint64_t n) {
    if (!ok_) return;
    if (pos_ + n > file_size_) {
      ok_ = false;
      return;
    }
    pos_ += n;
  }
  std::string text(std::uint64_t n) {
    if (!ok_ || pos_ + n > file_size_ || n > (1u << 20)) {
      ok_ = false;
      return {};
    }
    std::string s(static_cast<std::size_t>(n), '\0');
    in_.seekg(static_cast<std::streamoff>(pos_));
    in_.read(s.data(), static_cast<std::streamsize>(n));
    if (!in_) ok_ = false;
    pos_ += n;
    return s;
  }

 private:
  std::uint64_t get(int bytes) {
    if (!ok_ || pos_ + static_cast<std::uint64_t>(bytes) > file_size_) {
      ok_ = false;
      return 0;
    }
    std::array<unsigned char, 8> b{};
    in_.seekg(static_cast<std::streamoff>(pos_));
    in_.read(reinterpret_cast<char*>(b.data()), bytes);
    if (!in_) {
      ok_ = false;
      return 0;
    }
    pos_ += static_cast<std::uint64_t>(bytes);
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | b[static_cast<std::size_t>(i)];
    return v;
  }

  std::ifstream& in_;
  std::uint64_t file_size_;
  std::uint64_t pos_ = 0;
  bool ok_ = true;
};

std::uint64_t classic_type_size(std::uint64_t type) {
  switch (type) {
    case 1: case 2: case 7: return 1;   // byte, char, ubyte
    case 3: case 8: return 2;           // short, ushort
    case 4: case 5: case 9: return 4;   // int, float, uint
    case 6: case 10: case 11: return 8; // double, int64, uint64
    default: return 0;
  }
}

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

// ---- value unpacking ----

double default_fill(int type) {
  switch (type) {
    case NC_SHORT: return NC_FILL_SHORT;
    case NC_INT: return NC_FILL_INT;
    case NC_FLOAT: return static_cast<double>(NC_FILL_FLOAT);
    case NC_DOUBLE: return NC_FILL_DOUBLE;
    case NC_USHORT: return NC_FILL_USHORT;
    case NC_UINT: return NC_FILL_UINT;
    default: return nan;  // bytes and 64-bit integers: no default fill check
  }
}

}  // namespace

// ============================== Var / File ==============================

int Var::dim_index(std::string_view dim) const noexcept {
  for (std::size_t d = 0; d < dims.size(); ++d) {
    if (dims[d] == dim) return static_cast<int>(d);
  }
  return -1;
}

std::size_t Var::size() const noexcept {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

File::File(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  memory_ = find_memory_image(path_);  // an in-memory dataset (netcdf_memory.hpp)
  const bool remote = memory_ != nullptr || is_remote_forecast(path_);  // OPeNDAP: NetCDF-C opens the URL itself
  if (!remote && !std::filesystem::exists(path_, ec)) throw InputError(path_ + ": cannot open: no such file");
  if (!remote && std::filesystem::is_directory(path_, ec)) throw InputError(path_ + ": cannot open: it is a directory");
  if (!remote) check_netcdf_before_open(path_);
  // nc_open_mem only reads the bytes (NC_NOWRITE); memory_ keeps them alive while open.
  const int status =
      memory_ ? nc_open_mem(path_.c_str(), NC_NOWRITE, memory_->size(),
                            const_cast<unsigned char*>(memory_->data()), &ncid_)
              : nc_open(path_.c_str(), NC_NOWRITE, &ncid_);
  if (status != NC_NOERR) {
    ncid_ = -1;
    if (remote) {
      throw InputError(path_ + ": cannot open the OPeNDAP URL (" + nc_message(status) +
                       "; the server must be reachable from this machine)");
    }
    throw InputError(path_ + ": not a readable NetCDF file (" + nc_message(status) +
                     (status == NC_EHDFERR || status == NC_ENOTNC ? "; the file may be truncated or damaged" : "") +
                     ")");
  }
  try {
    int ndims = 0;
    int nvars = 0;
    int ngatts = 0;
    int unlimited = -1;
    nc_inq(ncid_, &ndims, &nvars, &ngatts, &unlimited);
    std::vector<int> dimids(static_cast<std::size_t>(std::max(ndims, 0)));
    int nd = 0;
    nc_inq_dimids(ncid_, &nd, dimids.data(), 0);
    std::map<int, std::pair<std::string, std::size_t>> dim_info;
    for (int id : dimids) {
      char name[NC_MAX_NAME + 1] = {};
      std::size_t len = 0;
      nc_inq_dim(ncid_, id, name, &len);
      dim_info[id] = {name, len};
      dims_[name] = len;
    }
    for (int varid = 0; varid < nvars; ++varid) {
      Var v;
      v.id = varid;
      char name[NC_MAX_NAME + 1] = {};
      nc_type type = NC_NAT;
      int vnd = 0;
      int natts = 0;
      std::array<int, NC_MAX_VAR_DIMS> vdims{};
      int st = nc_inq_var(ncid_, varid, name, &type, &vnd, vdims.data(), &natts);
      if (st != NC_NOERR) throw InputError(path_ + ": unreadable variable list (" + nc_message(st) + ")");
      v.name = name;
      v.type = type;
      for (int d = 0; d < vnd; ++d) {
        const auto& info = dim_info[vdims[static_cast<std::size_t>(d)]];
        v.dims.push_back(info.first);
        v.shape.push_back(info.second);
      }
      for (int a = 0; a < natts; ++a) {
        char aname[NC_MAX_NAME + 1] = {};
        nc_inq_attname(ncid_, varid, a, aname);
        nc_type atype = NC_NAT;
        std::size_t alen = 0;
        nc_inq_att(ncid_, varid, aname, &atype, &alen);
        const std::string an = aname;
        if (atype == NC_CHAR || atype == NC_STRING) {
          std::string text;
          check_declared_allocation(static_cast<double>(alen), 1.0, path_, v.name + "' attribute '" + aname);
          if (atype == NC_CHAR) {
            text.resize(alen);
            if (alen > 0) nc_get_att_text(ncid_, varid, aname, text.data());
            while (!text.empty() && text.back() == '\0') text.pop_back();
          } else if (alen > 0) {
            std::vector<char*> strings(alen, nullptr);
            if (nc_get_att_string(ncid_, varid, aname, strings.data()) == NC_NOERR) {
              text = strings[0] != nullptr ? strings[0] : "";
              nc_free_string(alen, strings.data());
            }
          }
          if (an == "standard_name") v.standard_name = trim(text);
          else if (an == "units") v.units = trim(text);
          else if (an == "axis") v.axis = trim(text);
          else if (an == "positive") v.positive = lower(trim(text));
          else if (an == "long_name") v.long_name = text;
          else if (an == "coordinates") v.coordinates = text;
          else if (an == "calendar") v.calendar = lower(trim(text));
          else if (an == "formula_terms") v.formula_terms = text;
          else if (an == "flag_meanings") v.flag_meanings = text;
          else if (an == "option_0") v.option_0 = lower(trim(text));
          else if (an == "option_1") v.option_1 = lower(trim(text));
          continue;
        }
        if (alen == 0) continue;
        check_declared_allocation(static_cast<double>(alen), sizeof(double), path_, v.name + "' attribute '" + aname);
        std::vector<double> values(alen);
        if (nc_get_att_double(ncid_, varid, aname, values.data()) != NC_NOERR) continue;
        if (an == "scale_factor") v.scale_factor = values[0];
        else if (an == "add_offset") v.add_offset = values[0];
        else if (an == "_FillValue") {
          v.fill_value = values[0];
          v.fill_type_differs = atype != type;
        } else if (an == "missing_value") v.missing_values = values;
        else if (an == "flag_values") v.flag_values = values;
      }
      vars_.push_back(std::move(v));
    }
  } catch (...) {
    nc_close(ncid_);
    ncid_ = -1;
    throw;
  }
  try {
    check_classic_size();
  } catch (...) {
    nc_close(ncid_);
    ncid_ = -1;
    throw;
  }
}

File::~File() {
  if (ncid_ >= 0) nc_close(ncid_);
}

File::File(File&& other) noexcept
    : path_(std::move(other.path_)),
      memory_(std::move(other.memory_)),
      ncid_(other.ncid_),
      vars_(std::move(other.vars_)),
      dims_(std::move(other.dims_)) {
  other.ncid_ = -1;
}

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    if (ncid_ >= 0) nc_close(ncid_);
    path_ = std::move(other.path_);
    memory_ = std::move(other.memory_);
    ncid_ = other.ncid_;
    vars_ = std::move(other.vars_);
    dims_ = std::move(other.dims_);
    other.ncid_ = -1;
  }
  return *this;
}

std::string File::format_name() const {
  int format = 0;
  nc_inq_format(ncid_, &format);
  switch (format) {
    case NC_FORMAT_CLASSIC: return "classic";
    case NC_FORMAT_64BIT_OFFSET: return "64-bit offset";
    case NC_FORMAT_CDF5: return "CDF-5";
    case NC_FORMAT_NETCDF4: return "netCDF-4";
    case NC_FORMAT_NETCDF4_CLASSIC: return "netCDF-4 classic model";
    default: return "unknown";
  }
}

// The classic formats store every variable at an offset given in the header;
// NetCDF-C returns zeros for data past the end of a truncated file without an
// error, so compare the file size with the extent the header describes.
void File::check_classic_size() const {
  int format = 0;
  nc_inq_format(ncid_, &format);
  if (format != NC_FORMAT_CLASSIC && format != NC_FORMAT_64BIT_OFFSET && format != NC_FORMAT_CDF5) return;
  if (memory_) return;  // written here, whole
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  if (ec) return;
  std::ifstream in(path_, std::ios::binary);
  if (!in) return;
  HeaderReader h(in, size);
  const std::string magic = h.text(4);
  if (!h.ok() || magic.substr(0, 3) != "CDF") return;
  const int version = magic[3];
  const bool v5 = version == 5;
  const auto count = [&] { return v5 ? h.u64() : h.u32(); };
  const std::uint64_t numrecs = count();
  const bool streaming = !v5 && numrecs == 0xFFFFFFFFu;
  const auto name = [&] { (void)h.text(pad4(count())); };
  // dimensions
  std::vector<std::uint64_t> dim_len;
  std::uint64_t tag = h.u32();
  std::uint64_t n = count();
  for (std::uint64_t i = 0; i < n && h.ok() && tag == 0x0A; ++i) {
    name();
    dim_len.push_back(count());
  }
  const auto skip_atts = [&] {
    const std::uint64_t atag = h.u32();
    const std::uint64_t na = count();
    for (std::uint64_t i = 0; i < na && h.ok() && atag == 0x0C; ++i) {
      name();
      const std::uint64_t type = h.u32();
      const std::uint64_t nelems = count();
      h.skip(pad4(nelems * classic_type_size(type)));
    }
  };
  skip_atts();
  struct Extent {
    std::string name;
    std::uint64_t begin, bytes;
    bool record;
  };
  std::vector<Extent> extents;
  tag = h.u32();
  n = count();
  for (std::uint64_t i = 0; i < n && h.ok() && tag == 0x0B; ++i) {
    Extent e;
    e.name = h.text(count());
    h.skip(pad4(e.name.size()) - e.name.size());
    const std::uint64_t nd = count();
    std::uint64_t elems = 1;
    e.record = false;
    for (std::uint64_t d = 0; d < nd && h.ok(); ++d) {
      const std::uint64_t id = count();
      const std::uint64_t len = id < dim_len.size() ? dim_len[static_cast<std::size_t>(id)] : 0;
      if (d == 0 && len == 0) {
        e.record = true;
      } else {
        elems *= len;
      }
    }
    skip_atts();
    const std::uint64_t type = h.u32();
    (void)(v5 ? h.u64() : h.u32());  // vsize (may be capped for huge variables: recomputed)
    e.begin = version == 1 ? h.u32() : h.u64();
    e.bytes = elems * classic_type_size(type);
    extents.push_back(e);
  }
  if (!h.ok()) {
    throw InputError(path_ + ": truncated or damaged NetCDF file: the header is cut short (" + std::to_string(size) +
                     " bytes)");
  }
  std::uint64_t record_size = 0;
  std::size_t record_vars = 0;
  for (const auto& e : extents) {
    if (e.record) {
      record_size += pad4(e.bytes);
      ++record_vars;
    }
  }
  if (record_vars == 1) {
    for (const auto& e : extents) {
      if (e.record) record_size = e.bytes;
    }
  }
  std::uint64_t expected = 0;
  std::string cut;
  std::uint64_t cut_begin = std::numeric_limits<std::uint64_t>::max();
  for (const auto& e : extents) {
    std::uint64_t end = e.begin + e.bytes;
    if (e.record) {
      if (streaming || numrecs == 0) continue;
      end = e.begin + (numrecs - 1) * record_size + e.bytes;
    }
    expected = std::max(expected, end);
    if (end > size && e.begin < cut_begin) {
      cut_begin = e.begin;
      cut = e.name;
    }
  }
  if (expected > size) {
    throw InputError(path_ + ": truncated NetCDF file: it has " + std::to_string(size) +
                     " bytes but its header describes " + std::to_string(expected) + " (data of variable '" + cut +
                     "' and after are cut off)");
  }
}

const Var* File::find(std::string_view name) const noexcept {
  for (const auto& v : vars_) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

const Var& File::get(std::string_view name) const {
  const Var* v = find(name);
  if (v == nullptr) fail(name, "is not in the file");
  return *v;
}

bool File::has_dim(std::string_view name) const noexcept { return dims_.find(name) != dims_.end(); }

std::size_t File::dim_length(std::string_view name) const noexcept {
  const auto it = dims_.find(name);
  return it == dims_.end() ? 0 : it->second;
}

std::optional<std::string> File::global_text(const std::string& name) const {
  nc_type type = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(ncid_, NC_GLOBAL, name.c_str(), &type, &len) != NC_NOERR || type != NC_CHAR) return std::nullopt;
  std::string text(len, '\0');
  if (len > 0) nc_get_att_text(ncid_, NC_GLOBAL, name.c_str(), text.data());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

std::optional<std::vector<double>> File::global_numbers(const std::string& name) const {
  nc_type type = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(ncid_, NC_GLOBAL, name.c_str(), &type, &len) != NC_NOERR || type == NC_CHAR || type == NC_STRING ||
      len == 0)
    return std::nullopt;
  std::vector<double> values(len);
  if (nc_get_att_double(ncid_, NC_GLOBAL, name.c_str(), values.data()) != NC_NOERR) return std::nullopt;
  return values;
}

std::string File::where(const Var& var) const { return where(var.name); }
std::string File::where(std::string_view var_name) const {
  return path_ + ": variable '" + std::string(var_name) + "'";
}
void File::fail(const Var& var, const std::string& what) const { fail(var.name, what); }
void File::fail(std::string_view var_name, const std::string& what) const {
  throw InputError(where(var_name) + " " + what);
}

void File::read(const Var& var, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                double* out) const {
  std::size_t n = 1;
  for (auto c : count) n *= c;
  if (n == 0) return;
  const int status = var.rank() == 0 ? nc_get_var_double(ncid_, var.id, out)
                                     : nc_get_vara_double(ncid_, var.id, start.data(), count.data(), out);
  if (status != NC_NOERR && status != NC_ERANGE) {
    fail(var, "cannot be read (" + nc_message(status) + "; the file may be truncated or damaged)");
  }
  const double fill = var.fill_value ? *var.fill_value : default_fill(var.type);
  const bool check_fill = !std::isnan(fill);
  const double scale = var.scale_factor;
  const double offset = var.add_offset;
  for (std::size_t i = 0; i < n; ++i) {
    const double raw = out[i];
    bool missing = check_fill && raw == fill;
    for (double m : var.missing_values) missing = missing || raw == m;
    double value = raw * scale + offset;
    if (var.fill_type_differs && var.fill_value && value == *var.fill_value) missing = true;
    if (missing || !std::isfinite(value) || std::abs(value) > 1e30) value = nan;
    out[i] = value;
  }
}

std::vector<double> File::read_all(const Var& var) const {
  double elements = 1.0;
  for (const std::size_t n : var.shape) elements *= static_cast<double>(n);
  check_declared_allocation(elements, sizeof(double), path_, var.name);
  std::vector<double> out(var.size());
  std::vector<std::size_t> start(var.rank(), 0);
  read(var, start, var.shape, out.data());
  return out;
}

double File::read_scalar(const Var& var) const {
  std::vector<std::size_t> start(var.rank(), 0);
  std::vector<std::size_t> count(var.rank(), 1);
  double value = nan;
  read(var, start, count, &value);
  return value;
}

// ============================== dataset ==============================

Dataset::Dataset(const std::vector<std::string>& paths, const std::map<std::string, std::string>& overrides,
                 const std::vector<std::string>& time_origins) {
  if (paths.empty()) throw InputError("no NetCDF files given");
  std::vector<File> files;
  std::vector<Schema> schemas;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    files.emplace_back(paths[i]);
    if (i < time_origins.size() && !time_origins[i].empty()) {
      auto own = overrides;  // this file's time_origin wins over the dataset's
      own["time_origin"] = time_origins[i];
      schemas.push_back(detect_schema(files.back(), own));
    } else {
      schemas.push_back(detect_schema(files.back(), overrides));
    }
  }
  // Order the files by their first time.
  std::vector<std::size_t> order(files.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto first = [&](std::size_t i) {
      const auto& t = schemas[i].times;
      return t.empty() ? -std::numeric_limits<double>::infinity() : *std::min_element(t.begin(), t.end());
    };
    return first(a) < first(b);
  });
  for (std::size_t i : order) {
    files_.push_back(std::move(files[i]));
    schemas_.push_back(std::move(schemas[i]));
  }
  const Schema& s0 = schemas_.front();
  for (std::size_t i = 1; i < schemas_.size(); ++i) {
    const Schema& si = schemas_[i];
    const auto differ = [&](const std::string& var, const std::string& what) {
      throw InputError(si.path + ": variable '" + var + "' " + what + " than in " + s0.path +
                       "; the files of one forecast must have the same grid");
    };
    if (si.u.name != s0.u.name || si.v.name != s0.v.name) differ(si.u.name, "has another velocity variable name");
    if (si.nx != s0.nx || si.ny != s0.ny) differ(si.u.name, "is on another horizontal grid");
    if (si.nz != s0.nz || si.vertical_kind != s0.vertical_kind) differ(si.u.name, "has other vertical levels");
    for (std::size_t k = 0; k < si.z_depth.size() && k < s0.z_depth.size(); ++k) {
      if (std::abs(si.z_depth[k] - s0.z_depth[k]) > 1e-6 * (1.0 + std::abs(s0.z_depth[k])))
        differ(si.vertical.name, "has other depths");
    }
    if (si.velocity_kind != s0.velocity_kind) differ(si.u.name, "is oriented otherwise");
    if (si.times.empty()) {
      throw InputError(si.path + ": variable 'time': no time axis, so it cannot be joined with " + s0.path);
    }
  }
  if (schemas_.size() > 1 && s0.times.empty()) {
    throw InputError(s0.path + ": variable 'time': no time axis, so it cannot be joined with " + schemas_[1].path);
  }
  for (std::size_t fi = 0; fi < schemas_.size(); ++fi) {
    for (std::size_t r = 0; r < schemas_[fi].times.size(); ++r) records_.push_back({schemas_[fi].times[r], fi, r});
  }
  std::stable_sort(records_.begin(), records_.end(),
                   [](const RecordRef& a, const RecordRef& b) { return a.epoch < b.epoch; });
  for (std::size_t r = 1; r < records_.size(); ++r) {
    if (std::abs(records_[r].epoch - records_[r - 1].epoch) < 1e-3) {
      const Schema& a = schemas_[records_[r - 1].file];
      const Schema& b = schemas_[records_[r].file];
      const std::string where = a.path == b.path ? a.path : a.path + " and " + b.path;
      throw InputError(where + ": variable '" + b.time.name + "' (time): time " +
                       format_iso8601_utc(records_[r].epoch) +
                       " appears twice; give each time once (records are not de-duplicated)");
    }
  }
}

std::string Dataset::names() const {
  std::string out;
  for (const auto& f : files_) out += (out.empty() ? "" : ", ") + f.path();
  return out;
}

// ============================== reading ==============================

namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

// Contiguous runs of valid indices: (position in the list, file start, count).
struct Run {
  std::size_t pos, start, count;
};
std::vector<Run> runs_of(const std::vector<std::size_t>& indices) {
  std::vector<Run> runs;
  for (std::size_t p = 0; p < indices.size(); ++p) {
    if (indices[p] == npos) continue;
    if (!runs.empty() && runs.back().pos + runs.back().count == p &&
        runs.back().start + runs.back().count == indices[p]) {
      ++runs.back().count;
    } else {
      runs.push_back({p, indices[p], 1});
    }
  }
  return runs;
}

// Reads `var` at rows ys and columns xs (file indices; npos: outside, NaN),
// record `record` of dimension tdim when the variable has it, all levels of
// zdim. Returns [k][row][column].
std::vector<double> read_slab(const File& f, const Var& var, const std::string& ydim, const std::string& xdim,
                              const std::string& tdim, std::size_t record, const std::string& zdim,
                              const std::vector<std::size_t>& ys, const std::vector<std::size_t>& xs,
                              std::size_t* nz_out = nullptr) {
  const int dy = var.dim_index(ydim);
  const int dx = var.dim_index(xdim);
  if (dy < 0 || dx < 0) f.fail(var, "is not on dimensions (" + ydim + ", " + xdim + ")");
  const int dz = zdim.empty() ? -1 : var.dim_index(zdim);
  const int dt = tdim.empty() ? -1 : var.dim_index(tdim);
  const std::size_t nz = dz >= 0 ? var.shape[static_cast<std::size_t>(dz)] : 1;
  if (nz_out != nullptr) *nz_out = nz;
  const std::size_t ny = ys.size();
  const std::size_t nx = xs.size();
  check_declared_allocation(static_cast<double>(nz) * static_cast<double>(ny) * static_cast<double>(nx),
                            sizeof(double), f.path(), var.name);
  std::vector<double> out(nz * ny * nx, nan);
  const auto yruns = runs_of(ys);
  const auto xruns = runs_of(xs);
  std::vector<double> buffer;
  for (const auto& yr : yruns) {
    for (const auto& xr : xruns) {
      std::vector<std::size_t> start(var.rank(), 0);
      std::vector<std::size_t> count(var.rank(), 1);
      for (std::size_t d = 0; d < var.rank(); ++d) {
        const int di = static_cast<int>(d);
        if (di == dy) {
          start[d] = yr.start;
          count[d] = yr.count;
        } else if (di == dx) {
          start[d] = xr.start;
          count[d] = xr.count;
        } else if (di == dz) {
          count[d] = nz;
        } else if (di == dt) {
          if (record >= var.shape[d]) f.fail(var, "has no record " + std::to_string(record));
          start[d] = record;
        } else if (var.shape[d] != 1) {
          f.fail(var, "has an unexpected dimension '" + var.dims[d] + "' of length " + std::to_string(var.shape[d]));
        }
      }
      buffer.resize(nz * yr.count * xr.count);
      f.read(var, start, count, buffer.data());
      // Strides of the roles in the buffer (row-major in storage order).
      std::vector<std::size_t> stride(var.rank(), 1);
      for (std::size_t d = var.rank(); d-- > 1;) stride[d - 1] = stride[d] * count[d];
      const std::size_t sz = dz >= 0 ? stride[static_cast<std::size_t>(dz)] : 0;
      const std::size_t sy = stride[static_cast<std::size_t>(dy)];
      const std::size_t sx = stride[static_cast<std::size_t>(dx)];
      for (std::size_t k = 0; k < nz; ++k) {
        for (std::size_t j = 0; j < yr.count; ++j) {
          double* row = out.data() + (k * ny + yr.pos + j) * nx + xr.pos;
          const double* src = buffer.data() + k * sz + j * sy;
          for (std::size_t i = 0; i < xr.count; ++i) row[i] = src[i * sx];
        }
      }
    }
  }
  return out;
}

std::vector<std::size_t> box_rows(const Box& box) {
  std::vector<std::size_t> ys(box.nj);
  for (std::size_t j = 0; j < box.nj; ++j) ys[j] = box.file_j(j);
  return ys;
}
std::vector<std::size_t> box_cols(const Box& box) {
  std::vector<std::size_t> xs(box.ni);
  for (std::size_t i = 0; i < box.ni; ++i) xs[i] = box.file_i(i);
  return xs;
}
// Faces around the box along one direction: face m (0..n) of node index
// first + m - shift, npos outside [0, n_faces).
std::vector<std::size_t> face_indices(std::size_t first, std::size_t n, int shift, std::size_t n_faces) {
  std::vector<std::size_t> out(n + 1, npos);
  for (std::size_t m = 0; m <= n; ++m) {
    const long idx = static_cast<long>(first) + static_cast<long>(m) - shift;
    if (idx >= 0 && idx < static_cast<long>(n_faces)) out[m] = static_cast<std::size_t>(idx);
  }
  return out;
}

}  // namespace

GridCoordinates read_coordinates(const Dataset& data) {
  const File& f = data.file(0);
  const Schema& s = data.schema();
  GridCoordinates c;
  std::vector<std::size_t> all_y(s.ny);
  std::vector<std::size_t> all_x(s.nx);
  for (std::size_t j = 0; j < s.ny; ++j) all_y[j] = j;
  for (std::size_t i = 0; i < s.nx; ++i) all_x[i] = i;
  if (s.lonlat_rank == 1) {
    c.lon = f.read_all(f.get(s.lon.name));
    c.lat = f.read_all(f.get(s.lat.name));
  } else if (s.lonlat_rank == 2) {
    c.lon = read_slab(f, f.get(s.lon.name), s.y_dim, s.x_dim, "", 0, "", all_y, all_x);
    c.lat = read_slab(f, f.get(s.lat.name), s.y_dim, s.x_dim, "", 0, "", all_y, all_x);
  }
  if (s.xy_rank == 1) {
    c.x = f.read_all(f.get(s.x.name));
    c.y = f.read_all(f.get(s.y.name));
  } else if (s.xy_rank == 2) {
    c.x = read_slab(f, f.get(s.x.name), s.y_dim, s.x_dim, "", 0, "", all_y, all_x);
    c.y = read_slab(f, f.get(s.y.name), s.y_dim, s.x_dim, "", 0, "", all_y, all_x);
  }
  for (double& value : c.x) value *= s.xy_to_m;
  for (double& value : c.y) value *= s.xy_to_m;
  return c;
}

StaticFields read_static(const Dataset& data, const Box& box, const GridCoordinates& coords) {
  const File& f = data.file(0);
  const Schema& s = data.schema();
  const std::size_t n = box.nodes();
  StaticFields st;
  st.lon.assign(n, nan);
  st.lat.assign(n, nan);
  st.x.assign(n, nan);
  st.y.assign(n, nan);
  const auto ys = box_rows(box);
  const auto xs = box_cols(box);
  for (std::size_t j = 0; j < box.nj; ++j) {
    for (std::size_t i = 0; i < box.ni; ++i) {
      const std::size_t node = j * box.ni + i;
      const std::size_t fi = xs[i];
      const std::size_t fj = ys[j];
      if (s.lonlat_rank == 1) {
        st.lon[node] = coords.lon[fi];
        st.lat[node] = coords.lat[fj];
      } else if (s.lonlat_rank == 2) {
        st.lon[node] = coords.lon[fj * s.nx + fi];
        st.lat[node] = coords.lat[fj * s.nx + fi];
      }
      if (s.xy_rank == 1) {
        st.x[node] = coords.x[fi];
        st.y[node] = coords.y[fj];
      } else if (s.xy_rank == 2) {
        st.x[node] = coords.x[fj * s.nx + fi];
        st.y[node] = coords.y[fj * s.nx + fi];
      }
    }
  }
  if (s.mask) {
    st.water = read_slab(f, f.get(s.mask.name), s.y_dim, s.x_dim, s.t_dim, 0, "", ys, xs);
    for (double& m : st.water) m = std::isnan(m) ? 0.0 : (((m >= 0.5) != s.mask_land_is_one) ? 1.0 : 0.0);
  } else {
    st.water.assign(n, 1.0);
  }
  if (s.h) {
    const Var& hv = f.get(s.h.name);
    st.h = read_slab(f, hv, s.y_dim, s.x_dim, s.t_dim, 0, "", ys, xs);
    double scale = length_unit_metres(hv.units);
    if (std::isnan(scale)) scale = 1.0;
    for (double& value : st.h) value *= scale;
  } else {
    st.h.assign(n, nan);
  }
  if (s.angle) {
    st.angle = read_slab(f, f.get(s.angle.name), s.y_dim, s.x_dim, s.t_dim, 0, "", ys, xs);
    for (double& value : st.angle) value *= s.angle_to_rad;
  } else {
    st.angle.assign(n, nan);
  }
  if (s.c_grid) {
    const auto xu = face_indices(box.i0, box.ni, s.u_shift, f.dim_length(s.u_x_dim));
    const auto yv = face_indices(box.j0, box.nj, s.v_shift, f.dim_length(s.v_y_dim));
    if (s.mask_u) {
      st.mask_u = read_slab(f, f.get(s.mask_u.name), s.u_y_dim, s.u_x_dim, "", 0, "", ys, xu);
    } else {
      st.mask_u.assign(box.nj * (box.ni + 1), 1.0);
      for (std::size_t j = 0; j < box.nj; ++j)
        for (std::size_t m = 0; m <= box.ni; ++m)
          if (xu[m] == npos) st.mask_u[j * (box.ni + 1) + m] = nan;
    }
    if (s.mask_v) {
      st.mask_v = read_slab(f, f.get(s.mask_v.name), s.v_y_dim, s.v_x_dim, "", 0, "", yv, xs);
    } else {
      st.mask_v.assign((box.nj + 1) * box.ni, 1.0);
      for (std::size_t m = 0; m <= box.nj; ++m)
        for (std::size_t i = 0; i < box.ni; ++i)
          if (yv[m] == npos) st.mask_v[m * box.ni + i] = nan;
    }
  }
  return st;
}

void read_record(const Dataset& data, std::size_t record, const Box& box, const StaticFields& statics,
                 RecordFields& out) {
  RecordRef ref;
  if (!data.records().empty()) ref = data.records()[record];
  const File& f = data.file(ref.file);
  const Schema& s = data.schema(ref.file);
  const Var& u = f.get(s.u.name);
  const Var& v = f.get(s.v.name);
  const std::size_t nodes = box.nodes();
  const std::size_t nz = s.nz;
  const auto ys = box_rows(box);
  const auto xs = box_cols(box);
  if (!s.c_grid) {
    out.a = read_slab(f, u, s.y_dim, s.x_dim, s.t_dim, ref.index, s.z_dim, ys, xs);
    out.b = read_slab(f, v, s.y_dim, s.x_dim, s.t_dim, ref.index, s.z_dim, ys, xs);
  } else {
    // C-grid: average the two faces around each rho point. A land-masked face
    // carries zero velocity (ROMS applies the mask to u and v); a face outside
    // the file or with a missing value makes the node's value unknown.
    const auto xu = face_indices(box.i0, box.ni, s.u_shift, f.dim_length(s.u_x_dim));
    const auto yv = face_indices(box.j0, box.nj, s.v_shift, f.dim_length(s.v_y_dim));
    const auto uf = read_slab(f, u, s.u_y_dim, s.u_x_dim, s.t_dim, ref.index, s.z_dim, ys, xu);
    const auto vf = read_slab(f, v, s.v_y_dim, s.v_x_dim, s.t_dim, ref.index, s.z_dim, yv, xs);
    const auto face = [](double value, double mask) {
      if (std::isnan(mask)) return nan;
      if (mask < 0.5) return 0.0;
      return value;
    };
    out.a.assign(nz * nodes, nan);
    out.b.assign(nz * nodes, nan);
    const std::size_t niu = box.ni + 1;
    for (std::size_t k = 0; k < nz; ++k) {
      for (std::size_t j = 0; j < box.nj; ++j) {
        for (std::size_t i = 0; i < box.ni; ++i) {
          const double u0 = face(uf[(k * box.nj + j) * niu + i], statics.mask_u[j * niu + i]);
          const double u1 = face(uf[(k * box.nj + j) * niu + i + 1], statics.mask_u[j * niu + i + 1]);
          const double v0 = face(vf[(k * (box.nj + 1) + j) * box.ni + i], statics.mask_v[j * box.ni + i]);
          const double v1 = face(vf[(k * (box.nj + 1) + j + 1) * box.ni + i], statics.mask_v[(j + 1) * box.ni + i]);
          out.a[(k * box.nj + j) * box.ni + i] = 0.5 * (u0 + u1);  // NaN unless both known
          out.b[(k * box.nj + j) * box.ni + i] = 0.5 * (v0 + v1);
        }
      }
    }
  }
  // Land (mask) has no current, whatever the file stores there.
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t node = 0; node < nodes; ++node) {
      if (statics.water[node] < 0.5) {
        out.a[k * nodes + node] = nan;
        out.b[k * nodes + node] = nan;
      }
    }
  }
  out.depth.assign(nz * nodes, nan);
  if (s.vertical_kind != VerticalKind::s_levels) {
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t node = 0; node < nodes; ++node) out.depth[k * nodes + node] = s.z_depth[k];
  } else {
    std::vector<double> zeta(nodes, 0.0);
    if (s.zeta) zeta = read_slab(f, f.get(s.zeta.name), s.y_dim, s.x_dim, s.t_dim, ref.index, "", ys, xs);
    std::vector<double> column(nz);
    for (std::size_t node = 0; node < nodes; ++node) {
      const double h = statics.h[node];
      if (std::isnan(h) || std::isnan(zeta[node])) continue;
      roms::level_depths(s.vtransform, s.s_rho, s.cs_r, s.hc, h, zeta[node], column);
      for (std::size_t k = 0; k < nz; ++k) out.depth[k * nodes + node] = column[k];
    }
  }
}

std::size_t record_read_bytes(const Schema& schema, const Box& box) noexcept {
  const std::size_t nz = schema.nz;
  const std::size_t ext = (box.ni + 1) * (box.nj + 1);
  // a, b, depth + (C-grid) two face slabs + one slab read buffer.
  return sizeof(double) * (3 * nz * box.nodes() + (schema.c_grid ? 2 : 0) * nz * ext + nz * ext + box.nodes());
}

}  // namespace auvplan::field::nc
