#include "field/netcdf_reader.hpp"

#include <netcdf.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>

#include "auvplan/error.hpp"
#include "auvplan/geo.hpp"
#include "field/forecast_paths.hpp"
#include "field/roms_vertical.hpp"

namespace auvplan::field::nc {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> words;
  std::istringstream in{std::string(s)};
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.substr(0, prefix.size()) == prefix;
}

bool one_of(std::string_view s, std::initializer_list<std::string_view> list) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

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

double time_unit_seconds(const std::string& unit) {
  const std::string u = lower(unit);
  if (one_of(u, {"seconds", "second", "secs", "sec", "s"})) return 1.0;
  if (one_of(u, {"minutes", "minute", "mins", "min"})) return 60.0;
  if (one_of(u, {"hours", "hour", "hrs", "hr", "h"})) return 3600.0;
  if (one_of(u, {"days", "day", "d"})) return 86400.0;
  if (one_of(u, {"weeks", "week"})) return 7.0 * 86400.0;
  return nan;
}

double length_unit_metres(const std::string& units) {
  const std::string u = lower(trim(units));
  if (u.empty() || one_of(u, {"m", "meter", "meters", "metre", "metres"})) return 1.0;
  if (one_of(u, {"km", "kilometer", "kilometers", "kilometre", "kilometres"})) return 1000.0;
  if (one_of(u, {"cm", "centimeter", "centimeters"})) return 0.01;
  return nan;
}

// ---- roles of dimensions ----

enum class Role { unknown, t, z, y, x };

bool is_lon_var(const Var& v) {
  const std::string sn = lower(v.standard_name);
  const std::string un = lower(v.units);
  return sn == "longitude" || one_of(un, {"degrees_east", "degree_east", "degree_e", "degrees_e", "degreee"}) ||
         one_of(v.name, {"lon", "longitude", "nav_lon", "lon_rho", "glamt", "Longitude"});
}
bool is_lat_var(const Var& v) {
  const std::string sn = lower(v.standard_name);
  const std::string un = lower(v.units);
  return sn == "latitude" || one_of(un, {"degrees_north", "degree_north", "degree_n", "degrees_n", "degreen"}) ||
         one_of(v.name, {"lat", "latitude", "nav_lat", "lat_rho", "gphit", "Latitude"});
}
bool is_time_units(const std::string& units) { return lower(units).find(" since ") != std::string::npos; }

Role coordinate_role(const Var& c) {
  const std::string axis = lower(c.axis);
  if (axis == "t") return Role::t;
  if (axis == "z") return Role::z;
  if (axis == "y") return Role::y;
  if (axis == "x") return Role::x;
  const std::string sn = lower(c.standard_name);
  if (sn == "time" || is_time_units(c.units)) return Role::t;
  if (!c.positive.empty() || one_of(sn, {"depth", "height", "altitude"}) || starts_with(sn, "ocean_s_coordinate") ||
      starts_with(sn, "ocean_sigma") || starts_with(sn, "ocean_double_sigma"))
    return Role::z;
  if (sn == "projection_y_coordinate" || sn == "grid_latitude" || is_lat_var(c)) return Role::y;
  if (sn == "projection_x_coordinate" || sn == "grid_longitude" || is_lon_var(c)) return Role::x;
  return Role::unknown;
}

Role name_role(std::string_view dim) {
  const std::string d = lower(dim);
  if (one_of(d, {"time", "t", "ocean_time", "mt", "time_counter", "valid_time"})) return Role::t;
  if (one_of(d, {"s_rho", "s_w", "depth", "z", "lev", "level", "deptht", "depthu", "depthv", "zlev", "sigma"}))
    return Role::z;
  if (starts_with(d, "eta_") || one_of(d, {"y", "lat", "latitude", "j", "nj", "yc", "rlat"})) return Role::y;
  if (starts_with(d, "xi_") || one_of(d, {"x", "lon", "longitude", "i", "ni", "xc", "rlon"})) return Role::x;
  return Role::unknown;
}

Role dim_role(const File& f, const std::string& dim) {
  if (const Var* c = f.find(dim); c != nullptr && c->rank() == 1 && c->dims[0] == dim) {
    const Role r = coordinate_role(*c);
    if (r != Role::unknown) return r;
  }
  return name_role(dim);
}

struct Roles {
  std::string t, z, y, x;
};

Roles velocity_roles(const File& f, const Var& var) {
  Roles r;
  std::vector<int> unknown;
  for (std::size_t d = 0; d < var.rank(); ++d) {
    std::string* slot = nullptr;
    switch (dim_role(f, var.dims[d])) {
      case Role::t: slot = &r.t; break;
      case Role::z: slot = &r.z; break;
      case Role::y: slot = &r.y; break;
      case Role::x: slot = &r.x; break;
      case Role::unknown: break;
    }
    if (slot != nullptr && slot->empty()) {
      *slot = var.dims[d];
    } else {
      unknown.push_back(static_cast<int>(d));
    }
  }
  // CF order (T, Z, Y, X): unresolved trailing dimensions are Y and X.
  std::vector<int> rest;
  for (auto it = unknown.rbegin(); it != unknown.rend(); ++it) {
    const auto& name = var.dims[static_cast<std::size_t>(*it)];
    if (r.x.empty() && var.shape[static_cast<std::size_t>(*it)] > 1) {
      r.x = name;
    } else if (r.y.empty() && var.shape[static_cast<std::size_t>(*it)] > 1) {
      r.y = name;
    } else {
      rest.insert(rest.begin(), *it);
    }
  }
  for (int d : rest) {
    const auto& name = var.dims[static_cast<std::size_t>(d)];
    if (var.shape[static_cast<std::size_t>(d)] <= 1) continue;
    if (r.t.empty() && (lower(name).find("time") != std::string::npos)) {
      r.t = name;
    } else if (r.z.empty()) {
      r.z = name;
    } else if (r.t.empty()) {
      r.t = name;
    } else {
      f.fail(var, "dimension '" + name + "' is neither time, depth, y nor x");
    }
  }
  if (r.x.empty() || r.y.empty()) f.fail(var, "has no horizontal (y, x) dimensions");
  return r;
}

// ---- variable search ----

const Var* override_var(const File& f, const std::map<std::string, std::string>& overrides, const std::string& key) {
  const auto it = overrides.find(key);
  if (it == overrides.end() || it->second.empty()) return nullptr;
  const Var* v = f.find(it->second);
  if (v == nullptr) {
    throw InputError(f.path() + ": variable '" + it->second + "' (given for '" + key + "') is not in the file");
  }
  return v;
}

bool has_override(const std::map<std::string, std::string>& overrides, const std::string& key) {
  const auto it = overrides.find(key);
  return it != overrides.end() && !it->second.empty();
}

bool on_dims(const Var& v, const std::string& ydim, const std::string& xdim) {
  if (!v.has_dim(ydim) || !v.has_dim(xdim)) return false;
  for (std::size_t d = 0; d < v.rank(); ++d) {
    if (v.dims[d] != ydim && v.dims[d] != xdim && v.shape[d] > 1) return false;
  }
  return true;
}

std::map<std::string, std::string> parse_formula_terms(const std::string& text) {
  // "s: s_rho C: Cs_r eta: zeta depth: h depth_c: hc"
  std::map<std::string, std::string> terms;
  const auto words = split_words(text);
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    if (!words[i].empty() && words[i].back() == ':') {
      terms[words[i].substr(0, words[i].size() - 1)] = words[i + 1];
      ++i;
    }
  }
  return terms;
}

struct VelocityPick {
  const Var* u = nullptr;
  const Var* v = nullptr;
  std::string u_how, v_how;
  int kind = -1;  // -1 decide from grid, 0 east/north, 1 grid-relative
};

int standard_name_kind(const std::string& standard_name, bool x_component) {
  const std::string sn = lower(standard_name);
  if (x_component) {
    if (one_of(sn, {"eastward_sea_water_velocity", "surface_eastward_sea_water_velocity",
                    "eastward_sea_water_velocity_assuming_no_tide", "baroclinic_eastward_sea_water_velocity",
                    "eastward_water_velocity"}))
      return 0;
    if (one_of(sn, {"x_sea_water_velocity", "sea_water_x_velocity", "surface_x_sea_water_velocity"})) return 1;
  } else {
    if (one_of(sn, {"northward_sea_water_velocity", "surface_northward_sea_water_velocity",
                    "northward_sea_water_velocity_assuming_no_tide", "baroclinic_northward_sea_water_velocity",
                    "northward_water_velocity"}))
      return 0;
    if (one_of(sn, {"y_sea_water_velocity", "sea_water_y_velocity", "surface_y_sea_water_velocity"})) return 1;
  }
  return -1;
}

// Best candidate of one class: the variable with the most dimensions (a 3-D
// current over a surface one), first in the file on a tie.
const Var* best_of(const File& f, auto&& predicate) {
  const Var* best = nullptr;
  for (const auto& v : f.variables()) {
    if (v.rank() < 2 || !predicate(v)) continue;
    if (best == nullptr || v.rank() > best->rank()) best = &v;
  }
  return best;
}

VelocityPick find_velocity(const File& f, const std::map<std::string, std::string>& overrides) {
  VelocityPick p;
  const auto pick_component = [&](bool x_comp, const Var*& out, std::string& how, int& kind) {
    const std::string key = x_comp ? "u" : "v";
    if (const Var* o = override_var(f, overrides, key)) {
      out = o;
      how = "override";
      kind = standard_name_kind(o->standard_name, x_comp);
      return;
    }
    for (int wanted : {0, 1}) {
      const Var* c = best_of(f, [&](const Var& v) { return standard_name_kind(v.standard_name, x_comp) == wanted; });
      if (c != nullptr) {
        out = c;
        how = "standard_name " + c->standard_name;
        kind = wanted;
        return;
      }
    }
    static const std::vector<std::string_view> east_u{"water_u", "uo", "ucur", "uoe"};
    static const std::vector<std::string_view> east_v{"water_v", "vo", "vcur", "von"};
    const auto& east_names = x_comp ? east_u : east_v;
    const auto in = [](std::string_view name, const std::vector<std::string_view>& list) {
      return std::find(list.begin(), list.end(), name) != list.end();
    };
    if (const Var* c = best_of(f, [&](const Var& v) { return in(v.name, east_names); })) {
      out = c;
      how = "name";
      kind = 0;
      return;
    }
    static const std::vector<std::string_view> plain_u{"u", "U"};
    static const std::vector<std::string_view> plain_v{"v", "V"};
    const auto& plain = x_comp ? plain_u : plain_v;
    if (const Var* c = best_of(f, [&](const Var& v) { return in(v.name, plain); })) {
      out = c;
      how = "name";
      kind = -1;
    }
  };
  int ku = -1;
  int kv = -1;
  pick_component(true, p.u, p.u_how, ku);
  pick_component(false, p.v, p.v_how, kv);
  if (p.u == nullptr || p.v == nullptr) {
    throw InputError(f.path() + ": no current velocity variables (variable '" + std::string(p.u ? "v" : "u") +
                     "'): looked for standard_name eastward_/northward_sea_water_velocity or "
                     "x_/y_sea_water_velocity, names water_u/water_v, uo/vo, u/v; name them with "
                     "variables u=... v=...");
  }
  if (ku >= 0 && kv >= 0 && ku != kv) {
    f.fail(*p.v, "is " + std::string(kv == 0 ? "east/north" : "grid-relative") + " but '" + p.u->name + "' is " +
                     (ku == 0 ? "east/north" : "grid-relative"));
  }
  p.kind = ku >= 0 ? ku : kv;
  return p;
}

const Var* find_lonlat_2d(const File& f, const Schema& s, bool lon, const Var& u) {
  const auto test = [&](const Var& v) { return lon ? is_lon_var(v) : is_lat_var(v); };
  // Named in the velocity's `coordinates` attribute, on the node grid.
  for (const auto& name : split_words(u.coordinates)) {
    if (const Var* c = f.find(name); c != nullptr && test(*c) && c->rank() == 2 && on_dims(*c, s.y_dim, s.x_dim))
      return c;
  }
  for (const auto& v : f.variables()) {
    if (v.rank() == 2 && on_dims(v, s.y_dim, s.x_dim) && test(v)) return &v;
  }
  return nullptr;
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
  const bool remote = is_remote_forecast(path_);  // OPeNDAP: NetCDF-C opens the URL itself
  if (!remote && !std::filesystem::exists(path_, ec)) throw InputError(path_ + ": cannot open: no such file");
  if (!remote && std::filesystem::is_directory(path_, ec)) throw InputError(path_ + ": cannot open: it is a directory");
  const int status = nc_open(path_.c_str(), NC_NOWRITE, &ncid_);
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
    : path_(std::move(other.path_)), ncid_(other.ncid_), vars_(std::move(other.vars_)), dims_(std::move(other.dims_)) {
  other.ncid_ = -1;
}

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    if (ncid_ >= 0) nc_close(ncid_);
    path_ = std::move(other.path_);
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

// ============================== time units ==============================

std::pair<double, double> parse_time_units(const std::string& units, const std::string& what) {
  static const std::regex pattern(
      R"(^\s*([A-Za-z]+)\s+since\s+(-?\d{1,4})-(\d{1,2})-(\d{1,2})(?:(?:T|\s+)(\d{1,2}):(\d{1,2})(?::(\d{1,2}(?:\.\d*)?))?)?\s*(Z|UTC|GMT|[+-]\d{1,2}(?::?\d{2})?)?\s*$)",
      std::regex::icase);
  std::smatch m;
  const auto bad = [&](const std::string& why) -> InputError {
    return InputError(what + ": time units '" + units + "' " + why +
                      " (expected 'UNITS since DATE', e.g. 'seconds since 1970-01-01 00:00:00')");
  };
  if (!std::regex_match(units, m, pattern)) throw bad("do not parse");
  const double unit = time_unit_seconds(m[1].str());
  if (std::isnan(unit)) throw bad("have an unknown unit '" + m[1].str() + "'");
  const long year = std::stol(m[2].str());
  const auto month = static_cast<unsigned>(std::stoul(m[3].str()));
  const auto day = static_cast<unsigned>(std::stoul(m[4].str()));
  const int hour = m[5].matched ? std::stoi(m[5].str()) : 0;
  const int minute = m[6].matched ? std::stoi(m[6].str()) : 0;
  const double second = m[7].matched ? std::stod(m[7].str()) : 0.0;
  static const unsigned month_days[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  if (month < 1 || month > 12 || day < 1 || day > month_days[month - 1] || (month == 2 && day == 29 && !leap) ||
      hour > 24 || minute > 59 || second >= 61.0)
    throw bad("have an invalid date");
  double offset = 0.0;
  if (m[8].matched) {
    const std::string z = m[8].str();
    if (z[0] == '+' || z[0] == '-') {
      const int sign = z[0] == '-' ? -1 : 1;
      std::string digits;
      for (char c : z.substr(1)) {
        if (c != ':') digits += c;
      }
      int hh = 0;
      int mm = 0;
      if (digits.size() <= 2) {
        hh = std::stoi(digits);
      } else {
        hh = std::stoi(digits.substr(0, digits.size() - 2));
        mm = std::stoi(digits.substr(digits.size() - 2));
      }
      offset = sign * (hh * 3600.0 + mm * 60.0);
    }
  }
  const double epoch = static_cast<double>(days_from_civil(year, month, day)) * 86400.0 + hour * 3600.0 +
                       minute * 60.0 + second - offset;
  return {unit, epoch};
}

// ============================== schema ==============================

Schema detect_schema(const File& f, const std::map<std::string, std::string>& overrides) {
  Schema s;
  s.path = f.path();
  const VelocityPick vp = find_velocity(f, overrides);
  const Var& u = *vp.u;
  const Var& v = *vp.v;
  s.u = {u.name, vp.u_how};
  s.v = {v.name, vp.v_how};

  const Roles ur = velocity_roles(f, u);
  const Roles vr = velocity_roles(f, v);
  s.t_dim = ur.t;
  s.z_dim = ur.z;
  s.u_x_dim = ur.x;
  s.u_y_dim = ur.y;
  s.v_x_dim = vr.x;
  s.v_y_dim = vr.y;
  if (vr.t != ur.t || vr.z != ur.z) f.fail(v, "has other time or depth dimensions than '" + u.name + "'");

  // ROMS/CROCO native C-grid: u on (eta_u, xi_u), v on (eta_v, xi_v), nodes at rho points.
  if (starts_with(ur.x, "xi_u") && starts_with(vr.y, "eta_v") && f.has_dim("xi_rho") && f.has_dim("eta_rho")) {
    s.c_grid = true;
    s.x_dim = "xi_rho";
    s.y_dim = "eta_rho";
  } else {
    if (vr.x != ur.x || vr.y != ur.y)
      f.fail(v, "is on other horizontal dimensions (" + vr.y + ", " + vr.x + ") than '" + u.name + "' (" + ur.y +
                    ", " + ur.x + ")");
    s.x_dim = ur.x;
    s.y_dim = ur.y;
  }
  s.nx = f.dim_length(s.x_dim);
  s.ny = f.dim_length(s.y_dim);
  s.nz = s.z_dim.empty() ? 1 : f.dim_length(s.z_dim);
  s.nt = s.t_dim.empty() ? 0 : f.dim_length(s.t_dim);
  if (s.nx < 2 || s.ny < 2) f.fail(u, "needs at least 2 x 2 grid nodes (has " + std::to_string(s.ny) + " x " +
                                          std::to_string(s.nx) + ")");

  // ---- horizontal coordinates ----
  const Var* lon = override_var(f, overrides, "lon");
  const Var* lat = override_var(f, overrides, "lat");
  std::string lon_how = lon ? "override" : "";
  std::string lat_how = lat ? "override" : "";
  if (lon == nullptr && s.c_grid && f.find("lon_rho")) {
    lon = f.find("lon_rho");
    lon_how = "name (ROMS rho points)";
  }
  if (lat == nullptr && s.c_grid && f.find("lat_rho")) {
    lat = f.find("lat_rho");
    lat_how = "name (ROMS rho points)";
  }
  const Var* xc = f.find(s.x_dim);
  const Var* yc = f.find(s.y_dim);
  if (xc != nullptr && (xc->rank() != 1 || xc->dims[0] != s.x_dim)) xc = nullptr;
  if (yc != nullptr && (yc->rank() != 1 || yc->dims[0] != s.y_dim)) yc = nullptr;
  if (lon == nullptr && xc != nullptr && is_lon_var(*xc)) {
    lon = xc;
    lon_how = xc->standard_name == "longitude" ? "standard_name longitude" : "units " + xc->units;
  }
  if (lat == nullptr && yc != nullptr && is_lat_var(*yc)) {
    lat = yc;
    lat_how = yc->standard_name == "latitude" ? "standard_name latitude" : "units " + yc->units;
  }
  if (lon == nullptr) {
    lon = find_lonlat_2d(f, s, true, u);
    if (lon) lon_how = lon->standard_name == "longitude" ? "standard_name longitude" : "name";
  }
  if (lat == nullptr) {
    lat = find_lonlat_2d(f, s, false, u);
    if (lat) lat_how = lat->standard_name == "latitude" ? "standard_name latitude" : "name";
  }
  if ((lon == nullptr) != (lat == nullptr)) {
    f.fail(lon ? "lat" : "lon", "not found although '" + std::string(lon ? lon->name : lat->name) + "' is");
  }
  if (lon != nullptr) {
    const bool r1 = lon->rank() == 1 && lat->rank() == 1 && lon->dims[0] == s.x_dim && lat->dims[0] == s.y_dim;
    const bool r2 = on_dims(*lon, s.y_dim, s.x_dim) && on_dims(*lat, s.y_dim, s.x_dim);
    if (!r1 && !r2) f.fail(*lon, "is not on the grid of '" + u.name + "' (" + s.y_dim + ", " + s.x_dim + ")");
    s.lonlat_rank = r1 ? 1 : 2;
    s.lon = {lon->name, lon_how};
    s.lat = {lat->name, lat_how};
  }
  // Projection x/y.
  const Var* px = override_var(f, overrides, "x");
  const Var* py = override_var(f, overrides, "y");
  std::string xy_how = "override";
  const auto is_projection = [](const Var* c) {
    if (c == nullptr || is_lon_var(*c) || is_lat_var(*c)) return false;
    const std::string sn = lower(c->standard_name);
    return sn == "projection_x_coordinate" || sn == "projection_y_coordinate" ||
           ((lower(c->axis) == "x" || lower(c->axis) == "y") && !std::isnan(length_unit_metres(c->units)));
  };
  if (px == nullptr && py == nullptr && is_projection(xc) && is_projection(yc)) {
    px = xc;
    py = yc;
    xy_how = xc->standard_name.empty() ? "axis X/Y" : "standard_name " + xc->standard_name;
  }
  if (px == nullptr && py == nullptr && s.c_grid && f.find("x_rho") && f.find("y_rho")) {
    px = f.find("x_rho");
    py = f.find("y_rho");
    xy_how = "name (ROMS rho points)";
  }
  if (px == nullptr && py == nullptr) {
    for (const auto& var : f.variables()) {
      if (var.rank() == 2 && on_dims(var, s.y_dim, s.x_dim) && lower(var.standard_name) == "projection_x_coordinate")
        px = &var;
      if (var.rank() == 2 && on_dims(var, s.y_dim, s.x_dim) && lower(var.standard_name) == "projection_y_coordinate")
        py = &var;
    }
    if (px && py) xy_how = "standard_name projection_x_coordinate";
  }
  if ((px == nullptr) != (py == nullptr)) f.fail(px ? "y" : "x", "(projection coordinate) not found");
  if (px != nullptr) {
    const bool r1 = px->rank() == 1 && py->rank() == 1 && px->dims[0] == s.x_dim && py->dims[0] == s.y_dim;
    const bool r2 = on_dims(*px, s.y_dim, s.x_dim) && on_dims(*py, s.y_dim, s.x_dim);
    if (!r1 && !r2) f.fail(*px, "is not on the grid of '" + u.name + "'");
    s.xy_rank = r1 ? 1 : 2;
    s.xy_to_m = length_unit_metres(px->units);
    if (std::isnan(s.xy_to_m)) f.fail(*px, "has units '" + px->units + "', not a length (m or km)");
    s.xy_units = px->units.empty() ? "m (no units attribute)" : px->units;
    const auto how_of = [&](const Var* c) {
      return xy_how.rfind("standard_name", 0) == 0 && !c->standard_name.empty() ? "standard_name " + c->standard_name
                                                                                 : xy_how;
    };
    s.x = {px->name, how_of(px)};
    s.y = {py->name, how_of(py)};
  }
  if (s.lonlat_rank == 0 && s.xy_rank == 0) {
    f.fail(s.x_dim, "(x coordinate): no longitude/latitude or projection x/y coordinates found for the grid of '" +
                        u.name + "'; name them with variables lon=... lat=... or x=... y=...");
  }
  if (s.lonlat_rank == 1) {
    const auto lon_values = f.read_all(*lon);
    if (lon_values.size() >= 2) {
      const double span = std::abs(lon_values.back() - lon_values.front());
      const double step = span / static_cast<double>(lon_values.size() - 1);
      s.lon_global = span + step >= 360.0 - 1e-6 * 360.0 && span < 360.0 + 0.5 * step;
    }
  }

  // ---- time ----
  if (!s.t_dim.empty()) {
    const Var* t = override_var(f, overrides, "time");
    std::string how = "override";
    if (t == nullptr) {
      if (const Var* c = f.find(s.t_dim); c != nullptr && c->rank() == 1 && c->dims[0] == s.t_dim) {
        t = c;
        how = c->standard_name == "time" ? "standard_name time" : "coordinate variable of dimension " + s.t_dim;
      }
    }
    if (t == nullptr) {
      for (const auto& var : f.variables()) {
        if (var.rank() == 1 && var.dims[0] == s.t_dim && (var.standard_name == "time" || is_time_units(var.units))) {
          t = &var;
          how = "units";
          break;
        }
      }
    }
    if (t == nullptr) f.fail(s.t_dim, "(time): no time coordinate for dimension '" + s.t_dim + "'");
    if (t->rank() != 1 || t->shape[0] != s.nt) f.fail(*t, "(time) is not a coordinate of dimension " + s.t_dim);
    s.time = {t->name, how};
    if (!t->calendar.empty() &&
        !one_of(t->calendar, {"gregorian", "standard", "proleptic_gregorian", "julian_gregorian"})) {
      f.fail(*t, "(time) has calendar '" + t->calendar + "'; only the Gregorian calendar is supported");
    }
    const auto [unit, origin] = parse_time_units(t->units, f.where(*t) + " (time)");
    s.time_units = t->units;
    const auto raw = f.read_all(*t);
    s.times.resize(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (!std::isfinite(raw[i])) f.fail(*t, "(time) has a missing value at record " + std::to_string(i));
      s.times[i] = origin + raw[i] * unit;
    }
  }

  // ---- vertical ----
  std::map<std::string, std::string> terms;
  if (!s.z_dim.empty()) {
    const Var* z = override_var(f, overrides, "depth");
    std::string how = "override";
    if (z == nullptr) {
      if (const Var* c = f.find(s.z_dim); c != nullptr && c->rank() == 1 && c->dims[0] == s.z_dim) {
        z = c;
        how = !c->standard_name.empty() ? "standard_name " + c->standard_name
                                        : "coordinate variable of dimension " + s.z_dim;
      }
    }
    if (z == nullptr) f.fail(s.z_dim, "(depth): no vertical coordinate for dimension '" + s.z_dim + "'");
    if (z->rank() != 1 || z->shape[0] != s.nz) f.fail(*z, "(depth) is not a coordinate of dimension " + s.z_dim);
    s.vertical = {z->name, how};
    const std::string sn = lower(z->standard_name);
    terms = parse_formula_terms(z->formula_terms);
    const bool s_levels = starts_with(sn, "ocean_s_coordinate") || z->name == "s_rho" || terms.count("C") > 0;
    if (s_levels) {
      s.vertical_kind = VerticalKind::s_levels;
      s.s_rho = f.read_all(*z);
      for (double value : s.s_rho) {
        if (!(value >= -1.0 - 1e-9 && value <= 1e-9)) f.fail(*z, "(s-coordinate) has a value outside [-1, 0]");
      }
      // Stretching curve C(s): a variable, or a global attribute (CROCO).
      std::string cs_name = terms.count("C") ? terms["C"] : "Cs_r";
      std::string cs_how = terms.count("C") ? "formula_terms of " + z->name : "name";
      if (has_override(overrides, "Cs_r")) {
        cs_name = overrides.at("Cs_r");
        cs_how = "override";
      }
      if (const Var* c = f.find(cs_name)) {
        s.cs_r = f.read_all(*c);
        s.cs_r_var = {cs_name, cs_how};
      } else if (auto g = f.global_numbers(cs_name)) {
        s.cs_r = *g;
        s.cs_r_var = {cs_name, "global attribute"};
      } else {
        f.fail(cs_name, "(s-coordinate stretching curve of '" + z->name + "') is not in the file");
      }
      if (s.cs_r.size() != s.nz) f.fail(cs_name, "has " + std::to_string(s.cs_r.size()) + " values, not " +
                                                    std::to_string(s.nz));
      for (double value : s.cs_r) {
        if (!std::isfinite(value)) f.fail(cs_name, "has a missing value");
      }
      // Critical depth hc.
      std::string hc_name = terms.count("depth_c") ? terms["depth_c"] : "hc";
      if (has_override(overrides, "hc")) hc_name = overrides.at("hc");
      if (const Var* c = f.find(hc_name)) {
        s.hc = f.read_scalar(*c);
        s.hc_var = {hc_name, terms.count("depth_c") ? "formula_terms of " + z->name : "name"};
      } else if (auto g = f.global_numbers(hc_name)) {
        s.hc = g->front();
        s.hc_var = {hc_name, "global attribute"};
      } else {
        f.fail(hc_name, "(s-coordinate critical depth) is not in the file");
      }
      if (!std::isfinite(s.hc) || s.hc < 0.0) f.fail(hc_name, "(critical depth) must be a number >= 0");
      // Vtransform.
      std::string vt_name = has_override(overrides, "Vtransform") ? overrides.at("Vtransform") : "Vtransform";
      if (const Var* c = f.find(vt_name)) {
        s.vtransform = static_cast<int>(std::lround(f.read_scalar(*c)));
        s.vtransform_var = {vt_name, "variable"};
      } else if (auto g = f.global_numbers(vt_name)) {
        s.vtransform = static_cast<int>(std::lround(g->front()));
        s.vtransform_var = {vt_name, "global attribute"};
      } else if (sn == "ocean_s_coordinate_g1" || sn == "ocean_s_coordinate_g2") {
        s.vtransform = sn.back() == '1' ? 1 : 2;
        s.vtransform_var = {z->name, "standard_name " + z->standard_name};
      } else if (auto t = f.global_text("VertCoordType")) {
        s.vtransform = lower(trim(*t)) == "new" ? 2 : 1;
        s.vtransform_var = {"VertCoordType", "global attribute"};
      } else {
        s.vtransform = 1;
        s.vtransform_var = {"Vtransform", "absent: 1 assumed (the ROMS default)"};
      }
      if (!roms::supported_vtransform(s.vtransform))
        f.fail(vt_name, "= " + std::to_string(s.vtransform) + ": only Vtransform 1 and 2 are supported");
      s.vertical_how = "ROMS s-coordinate, Vtransform " + std::to_string(s.vtransform);
    } else {
      s.vertical_kind = VerticalKind::z_levels;
      s.depth_to_m = length_unit_metres(z->units);
      if (std::isnan(s.depth_to_m)) f.fail(*z, "(depth) has units '" + z->units + "', not a length");
      s.z_depth = f.read_all(*z);
      for (double& value : s.z_depth) {
        if (!std::isfinite(value)) f.fail(*z, "(depth) has a missing value");
        value *= s.depth_to_m;
      }
      bool flip = false;
      if (z->positive == "up") {
        flip = true;
        s.vertical_how = "positive=up: flipped to depth";
      } else if (z->positive == "down") {
        s.vertical_how = "positive=down";
      } else if (one_of(sn, {"height", "altitude", "height_above_mean_sea_level"})) {
        flip = true;
        s.vertical_how = "standard_name " + sn + ": flipped to depth";
      } else {
        const bool all_nonpositive = std::all_of(s.z_depth.begin(), s.z_depth.end(), [](double d) { return d <= 0.0; });
        const bool some_negative = std::any_of(s.z_depth.begin(), s.z_depth.end(), [](double d) { return d < 0.0; });
        flip = all_nonpositive && some_negative;
        s.vertical_how = flip ? "no positive attribute, values <= 0: flipped to depth"
                              : "no positive attribute, values >= 0: depth";
      }
      if (flip) {
        for (double& value : s.z_depth) value = -value;
      }
      std::vector<double> sorted = s.z_depth;
      std::sort(sorted.begin(), sorted.end());
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
        f.fail(*z, "(depth) has a level twice");
    }
  } else {
    s.vertical_kind = VerticalKind::surface;
    s.vertical_how = "no vertical dimension: surface current at depth 0";
    s.z_depth = {0.0};
  }

  // ---- bottom depth h ----
  const auto find_2d = [&](const std::string& key, std::initializer_list<std::string_view> standard_names,
                           std::initializer_list<std::string_view> names, Found& found, bool with_time) -> const Var* {
    if (const Var* o = override_var(f, overrides, key)) {
      found = {o->name, "override"};
      return o;
    }
    const auto fits = [&](const Var& var) {
      if (!var.has_dim(s.y_dim) || !var.has_dim(s.x_dim)) return false;
      for (std::size_t d = 0; d < var.rank(); ++d) {
        const auto& dim = var.dims[d];
        if (dim == s.y_dim || dim == s.x_dim || var.shape[d] <= 1) continue;
        if (with_time && dim == s.t_dim) continue;
        return false;
      }
      return true;
    };
    for (const auto& var : f.variables()) {
      if (fits(var) && one_of(lower(var.standard_name), standard_names)) {
        found = {var.name, "standard_name " + var.standard_name};
        return &var;
      }
    }
    for (const auto& var : f.variables()) {
      if (fits(var) && one_of(var.name, names)) {
        found = {var.name, "name"};
        return &var;
      }
    }
    return nullptr;
  };
  const Var* hv = nullptr;
  if (s.vertical_kind == VerticalKind::s_levels && !has_override(overrides, "h")) {
    const std::string name = terms.count("depth") ? terms["depth"] : "h";
    hv = f.find(name);
    if (hv != nullptr) s.h = {name, terms.count("depth") ? "formula_terms of " + s.vertical.name : "name"};
    if (hv == nullptr) f.fail(name, "(bottom depth of the s-coordinate) is not in the file");
  } else {
    hv = find_2d("h",
                 {"sea_floor_depth_below_sea_level", "sea_floor_depth_below_geoid", "sea_floor_depth",
                  "sea_floor_depth_below_mean_sea_level", "model_sea_floor_depth_below_sea_level"},
                 {"h", "bathymetry", "deptho", "bathy", "depth_bottom"}, s.h, false);
  }
  (void)hv;

  // ---- free surface (s-levels only) ----
  if (s.vertical_kind == VerticalKind::s_levels) {
    if (!has_override(overrides, "zeta") && terms.count("eta") && f.find(terms["eta"])) {
      s.zeta = {terms["eta"], "formula_terms of " + s.vertical.name};
    } else {
      (void)find_2d("zeta",
                    {"sea_surface_height", "sea_surface_elevation", "sea_surface_height_above_geoid",
                     "sea_surface_height_above_sea_level"},
                    {"zeta", "ssh", "zos"}, s.zeta, true);
    }
  }

  // ---- mask ----
  const Var* mv = nullptr;
  if (s.c_grid && !has_override(overrides, "mask") && f.find("mask_rho")) {
    mv = f.find("mask_rho");
    s.mask = {"mask_rho", "name (ROMS rho points)"};
  } else {
    mv = find_2d("mask", {"sea_binary_mask", "land_binary_mask", "area_type"},
                 {"mask", "land_mask", "landmask", "sea_mask", "tmask"}, s.mask, false);
  }
  if (mv != nullptr) {
    s.mask_land_is_one = lower(mv->standard_name) == "land_binary_mask";
    if (mv->option_1.find("land") != std::string::npos) s.mask_land_is_one = true;
    const auto meanings = split_words(lower(mv->flag_meanings));
    if (meanings.size() == mv->flag_values.size()) {
      for (std::size_t k = 0; k < meanings.size(); ++k) {
        if (meanings[k].find("land") != std::string::npos) s.mask_land_is_one = mv->flag_values[k] >= 0.5;
      }
    }
  }
  if (s.c_grid) {
    if (const Var* m = f.find("mask_u"); m != nullptr && on_dims(*m, s.u_y_dim, s.u_x_dim))
      s.mask_u = {"mask_u", "name (ROMS u points)"};
    if (const Var* m = f.find("mask_v"); m != nullptr && on_dims(*m, s.v_y_dim, s.v_x_dim))
      s.mask_v = {"mask_v", "name (ROMS v points)"};
  }

  // ---- velocity kind and grid angle ----
  const Var* av = find_2d("angle", {}, {"angle"}, s.angle, false);
  if (av != nullptr) {
    const std::string au = lower(av->units);
    s.angle_to_rad = starts_with(au, "deg") ? std::numbers::pi / 180.0 : 1.0;
  }
  if (const auto it = overrides.find("velocity_kind"); it != overrides.end() && !it->second.empty()) {
    if (it->second == "east_north") {
      s.velocity_kind = VelocityKind::east_north;
    } else if (it->second == "grid_relative") {
      s.velocity_kind = VelocityKind::grid_relative;
    } else {
      throw InputError(f.path() + ": velocity_kind='" + it->second + "': expected east_north or grid_relative");
    }
    s.velocity_kind_how = "override";
  } else if (vp.kind == 0) {
    s.velocity_kind = VelocityKind::east_north;
    s.velocity_kind_how = "standard_name or name says eastward/northward";
  } else if (vp.kind == 1) {
    s.velocity_kind = VelocityKind::grid_relative;
    s.velocity_kind_how = "standard_name says along the grid's x/y";
  } else if (s.c_grid || av != nullptr || (s.xy_rank > 0 && s.lonlat_rank != 1)) {
    s.velocity_kind = VelocityKind::grid_relative;
    s.velocity_kind_how = std::string("plain names u/v on a ") +
                          (s.c_grid ? "ROMS grid" : av != nullptr ? "grid with 'angle'" : "projected grid") +
                          ": taken as grid-relative";
  } else {
    s.velocity_kind = VelocityKind::east_north;
    s.velocity_kind_how = "plain names u/v on a longitude/latitude grid: taken as east/north";
  }

  // ---- C-grid layout ----
  if (s.c_grid) {
    const std::size_t nxu = f.dim_length(s.u_x_dim);
    const std::size_t nyu = f.dim_length(s.u_y_dim);
    const std::size_t nxv = f.dim_length(s.v_x_dim);
    const std::size_t nyv = f.dim_length(s.v_y_dim);
    if (nyu != s.ny) f.fail(u, "has " + std::to_string(nyu) + " rows (" + s.u_y_dim + "), rho points have " +
                                   std::to_string(s.ny));
    if (nxv != s.nx) f.fail(v, "has " + std::to_string(nxv) + " columns (" + s.v_x_dim + "), rho points have " +
                                   std::to_string(s.nx));
    // Which rho points a u point lies between: u[k] between rho k-1+shift and k+shift.
    // Checked against the masks where the file has them: mask_u = mask_rho(left) * mask_rho(right).
    const auto check = [&](bool along_x, std::size_t n_face, std::size_t n_rho, const Found& face_mask, int& shift,
                           std::string& how_out) {
      const std::string face_dim = along_x ? s.u_x_dim : s.v_y_dim;
      const std::string rho_dim = along_x ? s.x_dim : s.y_dim;
      std::string how = face_dim + " = " + std::to_string(n_face) + ", " + rho_dim + " = " + std::to_string(n_rho);
      shift = 1;
      if (face_mask && mv != nullptr) {
        const auto rho = f.read_all(*mv);
        const auto face = f.read_all(f.get(face_mask.name));
        const Var& fm = f.get(face_mask.name);
        const bool fm_yx = fm.dim_index(along_x ? s.u_y_dim : s.v_y_dim) < fm.dim_index(along_x ? s.u_x_dim : s.v_x_dim);
        const bool rho_yx = mv->dim_index(s.y_dim) < mv->dim_index(s.x_dim);
        const std::size_t face_cols = along_x ? n_face : s.nx;
        const std::size_t face_rows = along_x ? s.ny : n_face;
        const auto rho_at = [&](std::size_t j, std::size_t i) {
          return rho_yx ? rho[j * s.nx + i] : rho[i * s.ny + j];
        };
        const auto face_at = [&](std::size_t j, std::size_t i) {
          return fm_yx ? face[j * face_cols + i] : face[i * face_rows + j];
        };
        std::array<std::size_t, 2> mismatch{};
        std::array<std::size_t, 2> tested{};
        for (int sh = 0; sh <= 1; ++sh) {
          for (std::size_t j = 0; j < face_rows; ++j) {
            for (std::size_t i = 0; i < face_cols; ++i) {
              const std::size_t k = along_x ? i : j;
              const long a = static_cast<long>(k) - 1 + sh;
              const long b = static_cast<long>(k) + sh;
              if (a < 0 || b >= static_cast<long>(n_rho)) continue;
              const double ra = along_x ? rho_at(j, static_cast<std::size_t>(a)) : rho_at(static_cast<std::size_t>(a), i);
              const double rb = along_x ? rho_at(j, static_cast<std::size_t>(b)) : rho_at(static_cast<std::size_t>(b), i);
              const double fv = face_at(j, i);
              if (std::isnan(ra) || std::isnan(rb) || std::isnan(fv)) continue;
              const bool wet_faces = (ra >= 0.5) && (rb >= 0.5);
              ++tested[static_cast<std::size_t>(sh)];
              if (wet_faces != (fv >= 0.5)) ++mismatch[static_cast<std::size_t>(sh)];
            }
          }
        }
        shift = mismatch[0] < mismatch[1] ? 0 : 1;
        const auto si = static_cast<std::size_t>(shift);
        how += ": " + face_mask.name + " is the product of the " + mv->name + " of its two rho neighbours at " +
               std::to_string(tested[si] - mismatch[si]) + " of " + std::to_string(tested[si]) + " points with " +
               (along_x ? "u[i] between rho i" : "v[j] between rho j") + (shift == 1 ? " and +1" : " and -1") +
               " (at " + std::to_string(tested[1 - si] - mismatch[1 - si]) + " of " +
               std::to_string(tested[1 - si]) + " the other way)";
      } else {
        how += std::string(": ") + (along_x ? "u[i] taken between rho i and +1" : "v[j] taken between rho j and +1") +
               " (the ROMS convention; no masks to check)";
      }
      how_out += (how_out.empty() ? "" : "; ") + how;
    };
    check(true, nxu, s.nx, s.mask_u, s.u_shift, s.c_grid_how);
    check(false, nyv, s.ny, s.mask_v, s.v_shift, s.c_grid_how);
  }
  return s;
}

// ============================== dataset ==============================

Dataset::Dataset(const std::vector<std::string>& paths, const std::map<std::string, std::string>& overrides) {
  if (paths.empty()) throw InputError("no NetCDF files given");
  std::vector<File> files;
  std::vector<Schema> schemas;
  for (const auto& p : paths) {
    files.emplace_back(p);
    schemas.push_back(detect_schema(files.back(), overrides));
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
