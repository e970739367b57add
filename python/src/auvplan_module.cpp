// auvplan._auvplan: the Python binding. A thin layer over the public C++ API
// (include/auvplan/): it converts arguments, releases the GIL while planning,
// turns progress hooks into Python calls (and Ctrl-C into Cancelled), and maps
// auvplan::Error codes to Python exceptions. The Python package (auvplan/)
// builds the user-facing API on it.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "auvplan/auvplan.hpp"
#include "auvplan/netcdf_memory.hpp"

namespace py = pybind11;
using namespace auvplan;

namespace {

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::uint64_t monotonic_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

// Progress hooks from the search's thread: the Python callable (if any) is
// called with the GIL held, and pending signals are checked there; a raised
// exception (KeyboardInterrupt from Ctrl-C, or the callable's own) is kept and
// the plan stopped with Cancelled, then re-raised by the caller.
class PythonProgress final : public SearchProgress {
 public:
  PythonProgress(py::object callback, std::thread::id caller) : callback_(std::move(callback)), caller_(caller) {}

  void on_progress(std::uint64_t expanded, std::uint64_t nodes) override {
    poll("search", [&](py::dict& d) {
      d["expanded"] = expanded;
      d["nodes"] = nodes;
    });
  }
  void on_refine(std::uint64_t evaluations, std::uint64_t budget, double best_arrival) override {
    poll("refine", [&](py::dict& d) {
      d["evaluations"] = evaluations;
      d["budget"] = budget;
      d["best_arrival"] = best_arrival;
    });
  }
  void on_departures(std::size_t done, std::size_t total) override {
    poll("departures", [&](py::dict& d) {
      d["done"] = done;
      d["total"] = total;
    });
  }
  void on_search(std::size_t index, std::size_t total) override {
    poll("departure", [&](py::dict& d) {
      d["index"] = index;
      d["total"] = total;
    });
  }

  // Rethrows what stopped the plan (the caller holds the GIL).
  void rethrow_pending() {
    if (pending_) {
      py::error_already_set e = std::move(*pending_);
      pending_.reset();
      throw e;
    }
  }

 private:
  template <class Fill>
  void poll(const char* stage, Fill&& fill) {
    if (stopped_.load()) throw Cancelled();
    // Without a callable, signals only; at most every 20 ms (the GIL costs).
    if (callback_.is_none()) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_check_ < std::chrono::milliseconds(20)) return;
      last_check_ = now;
    }
    py::gil_scoped_acquire gil;
    try {
      // Python runs signal handlers on the main thread only.
      if (std::this_thread::get_id() == caller_ && PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback_.is_none()) {
        py::dict info;
        info["stage"] = stage;
        fill(info);
        callback_(info);
      }
    } catch (py::error_already_set& e) {
      pending_.emplace(std::move(e));
      stopped_.store(true);
      throw Cancelled();
    }
  }

  py::object callback_;
  std::thread::id caller_;
  std::chrono::steady_clock::time_point last_check_{};
  std::atomic<bool> stopped_{false};
  std::optional<py::error_already_set> pending_;
};

struct PlanOptions {
  std::string executor = "serial";
  std::string level = "expansion";
  int workers = 1;
  std::string depart_window;
  std::optional<bool> refine;
  std::string from;
  std::string at;
  int max_labels = 0;
};

// What a plan returns: the result, the candidates of a sweep and the CPU time,
// so the JSON document is the CLI's; plus the interval the plan ran in (ns of
// the monotonic clock, GIL released) for tests that prove plans overlap.
struct PyResult {
  PlanResult result;
  std::vector<DepartureCandidate> candidates;
  double cpu_seconds = -1.0;
  std::uint64_t started_ns = 0;
  std::uint64_t finished_ns = 0;
  std::string document;  // evaluate with guidance: its own JSON document (else result_json's)
  std::optional<GuidedPlan> guided;  // plan of a mission with <guidance>: the exported list (run.hpp)
  ExportOptions exports;             // the mission's export settings (mission_export_options), as the CLI's
};

// What the exports write: the guided plan's chosen list, else the route.
const PlanResult& exported(const PyResult& r) { return r.guided ? r.guided->exported : r.result; }
ExportOptions export_options(const PyResult& r) { return r.guided ? r.guided->export_options : r.exports; }

Mission mission_with_current(const Mission& given, const std::vector<std::string>& current) {
  Mission mission = given;
  if (current.empty()) return mission;
  if (mission.scenarios) throw InputError("current: not available for missions with <scenarios>");
  if (mission.current.model != "netcdf") throw InputError("current: the mission's current model is not netcdf");
  mission.current.files = current;
  mission.current.file_time_origins.clear();  // the mission's time_origin belonged to its own <file>s
  return mission;
}

PyResult plan(const Mission& given, const std::vector<std::string>& current, const PlanOptions& o,
              const py::object& progress_callback) {
  const Mission mission = mission_with_current(given, current);
  PythonProgress progress(progress_callback, std::this_thread::get_id());
  PyResult out;
  try {
    py::gil_scoped_release release;
    out.started_ns = monotonic_ns();
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    ExecutorOptions e;
    e.executor = o.executor;
    e.level = o.level;
    e.workers = o.workers;
    const ExecutorConfig config = make_executor_config(e);
    if (config.kind == ExecutorKind::mpi || config.kind == ExecutorKind::hybrid) {
      throw InputError("executor '" + o.executor + "': MPI runs under mpirun with the command-line tool");
    }
    if (mission.scenarios) {
      Mission m = mission;
      if (o.refine) m.search.refine = *o.refine;
      const ScenarioPlanner planner(std::move(m));
      // from_ and at as for one scenario (the first one's clock and frame), as the CLI does.
      const PlanRequest single = replanning_request(planner.scenario(0), o.from, o.at);
      ScenarioRequest request;
      request.depart_time = single.depart_time;
      request.start = single.start;
      request.max_labels_per_node = static_cast<std::size_t>(o.max_labels);
      request.progress = &progress;
      PlanRun run = run_plan_scenarios(planner, config, request, o.depart_window);
      finish_plan_result(planner.scenario(0), run.result, std::nullopt, config,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      out.result = std::move(run.result);
      out.candidates = std::move(run.candidates);
    } else {
      Mission m = mission;
      if (!o.depart_window.empty()) (void)parse_departure_window(o.depart_window, mission_clock(m));
      if (o.refine) m.search.refine = *o.refine;
      const Planner planner(std::move(m));
      const PlanRequest base = replanning_request(planner, o.from, o.at);
      PlanRun run = run_plan_local(planner, base, config, o.depart_window, &progress);
      finish_plan_result(planner, run.result, base.start, config,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      out.cpu_seconds = process_cpu_seconds() - cpu_start;
      out.guided = plan_guidance(planner, run.result);  // after the timings, as the CLI
      out.exports = mission_export_options(planner.mission());
      out.result = std::move(run.result);
      out.candidates = std::move(run.candidates);
    }
    if (out.cpu_seconds < 0.0) out.cpu_seconds = process_cpu_seconds() - cpu_start;
    out.finished_ns = monotonic_ns();
  } catch (const Cancelled&) {
    progress.rethrow_pending();
    throw;
  }
  return out;
}

MemoryAttribute attribute_value(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bytes>(value)) return value.cast<std::string>();
  const py::array_t<double, py::array::c_style | py::array::forcecast> numbers =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!numbers) throw InputError("attribute value is neither text nor numbers");
  return std::vector<double>(numbers.data(), numbers.data() + numbers.size());
}

std::vector<std::pair<std::string, MemoryAttribute>> attributes(const py::dict& attrs) {
  std::vector<std::pair<std::string, MemoryAttribute>> out;
  for (const auto& [key, value] : attrs) out.emplace_back(py::str(key).cast<std::string>(), attribute_value(value));
  return out;
}

// dims: [(name, length)]; variables: [(name, (dims...), float64 array, {attrs})]; attrs: {global}.
std::shared_ptr<NetcdfMemoryImage> make_image(const std::vector<std::pair<std::string, std::size_t>>& dims,
                                              const py::list& variables, const py::dict& global,
                                              const std::string& label) {
  MemoryDataset dataset;
  dataset.dims = dims;
  for (const py::handle item : variables) {
    const py::tuple t = item.cast<py::tuple>();
    MemoryVariable v;
    v.name = t[0].cast<std::string>();
    v.dims = t[1].cast<std::vector<std::string>>();
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t[2]);
    if (!values) throw InputError(label + ": variable '" + v.name + "': values are not numbers");
    v.values.assign(values.data(), values.data() + values.size());
    try {
      v.attributes = attributes(t[3].cast<py::dict>());
    } catch (const InputError& e) {
      throw InputError(label + ": variable '" + v.name + "': " + e.what());
    }
    dataset.variables.push_back(std::move(v));
  }
  dataset.attributes = attributes(global);
  py::gil_scoped_release release;
  return std::make_shared<NetcdfMemoryImage>(dataset, label);
}

// evaluate(): the CLI's `auvplan evaluate`, a route file, waypoints or the straight line.
PyResult evaluate(const Mission& given, const std::vector<std::string>& current, const std::string& route,
                  const std::vector<std::pair<double, double>>& waypoints, bool straight, const std::string& profile,
                  const std::string& at, const std::string& guidance) {
  const Mission mission = mission_with_current(given, current);
  EvaluateRequest request;
  request.route = route;
  for (const auto& [x, y] : waypoints) request.waypoints.push_back({x, y});
  request.straight = straight;
  request.profile = profile;
  request.at = at;
  request.guidance = guidance;
  PyResult out;
  out.exports = mission_export_options(mission);
  py::gil_scoped_release release;
  EvaluateRun run = run_evaluate(mission, request);
  if (run.guided) out.document = guided_result_json(run.result, *run.guided, guided_route(run.result), *run.guidance);
  out.result = std::move(run.result);
  return out;
}

std::string sample(const Mission& given, const std::vector<std::string>& current, const std::vector<double>& times,
                   int nx, int ny, double z_top, double z_bottom) {
  const Mission mission_in = mission_with_current(given, current);
  py::gil_scoped_release release;
  const Planner planner(mission_in);
  const Mission& mission = planner.mission();
  FieldSampling sampling;
  sampling.nx = nx;
  sampling.ny = ny;
  sampling.z_top = z_top;
  sampling.z_bottom = z_bottom;
  sampling.times = times.empty() ? std::vector<double>{mission.start_time} : times;
  check_option_times("times", sampling.times);
  if (static_cast<double>(nx) * ny * static_cast<double>(sampling.times.size()) > 1e7) {
    throw InputError("sample: nx x ny x times must be at most 1e7 points");
  }
  std::optional<LocalFrame> frame;
  if (mission.geodetic) frame.emplace(mission.geodetic->origin.lon, mission.geodetic->origin.lat);
  return sample_field_json(planner.field(), mission.region, sampling, frame ? &*frame : nullptr);
}

}  // namespace

PYBIND11_MODULE(_auvplan, m) {
  m.doc() = "auvplan's C++ library (internal; use the auvplan package)";
  m.attr("version") = std::string(auvplan::version_string);

  // Exceptions by error code; the package gives them their public names.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<Error> output_error(m, "OutputError", error.ptr());
  static py::exception<Error> worker_error(m, "WorkerError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "cancelled");
    } catch (const Error& e) {
      switch (e.code()) {
        case ErrorCode::invalid_input: PyErr_SetString(input_error.ptr(), e.what()); break;
        case ErrorCode::output_failed: PyErr_SetString(output_error.ptr(), e.what()); break;
        case ErrorCode::worker_failed: PyErr_SetString(worker_error.ptr(), e.what()); break;
        default: PyErr_SetString(error.ptr(), e.what()); break;
      }
    }
  });

  py::class_<Mission>(m, "Mission")
      .def_static("read", [](const std::string& path) { return read_mission(path); }, py::arg("path"))
      .def_static("parse", [](const std::string& xml, const std::string& source) { return parse_mission(xml, source); },
                  py::arg("xml"), py::arg("source"))
      .def_property_readonly("name", [](const Mission& x) { return x.name; })
      .def_property_readonly("source", [](const Mission& x) { return x.source; })
      .def_property_readonly("geodetic", [](const Mission& x) { return x.geodetic.has_value(); })
      .def_property_readonly("has_scenarios", [](const Mission& x) { return x.scenarios.has_value(); })
      .def_property_readonly("current_model", [](const Mission& x) { return x.current.model; })
      .def_property_readonly("current_files", [](const Mission& x) { return x.current.files; })
      .def_property_readonly("start_time", [](const Mission& x) { return x.start_time; })
      .def_property_readonly("start_epoch", [](const Mission& x) -> std::optional<double> {
        const MissionClock c = mission_clock(x);
        if (!c.epoch_of_zero) return std::nullopt;
        return *c.epoch_of_zero;
      })
      .def("parse_time", [](const Mission& x, const std::string& text, const std::string& what) {
        return parse_mission_time(text, mission_clock(x), what);
      });

  py::class_<PlanOptions>(m, "PlanOptions")
      .def(py::init<>())
      .def_readwrite("executor", &PlanOptions::executor)
      .def_readwrite("level", &PlanOptions::level)
      .def_readwrite("workers", &PlanOptions::workers)
      .def_readwrite("depart_window", &PlanOptions::depart_window)
      .def_readwrite("refine", &PlanOptions::refine)
      .def_readwrite("from_", &PlanOptions::from)
      .def_readwrite("at", &PlanOptions::at)
      .def_readwrite("max_labels", &PlanOptions::max_labels);

  py::class_<PyResult>(m, "Result")
      .def_property_readonly("status", [](const PyResult& r) { return std::string(to_string(r.result.status)); })
      .def_property_readonly("guided", [](const PyResult& r) { return r.guided.has_value(); })
      .def_property_readonly("profiles", [](const PyResult& r) {
        std::vector<std::pair<double, double>> out;
        for (const DiveProfile& p : r.result.profiles) out.emplace_back(p.climb_to, p.dive_to);
        return out;
      })
      .def_property_readonly("start_epoch", [](const PyResult& r) -> std::optional<double> {
        if (!r.result.geo) return std::nullopt;
        return r.result.geo->start_epoch;
      })
      .def_property_readonly("interval_ns", [](const PyResult& r) { return std::make_pair(r.started_ns, r.finished_ns); })
      .def("json", [](const PyResult& r, int indent) {
             if (!r.document.empty()) return r.document;
             if (r.guided) return guided_plan_json(r.result, *r.guided, r.candidates, r.cpu_seconds, indent);
             return result_json(r.result, r.candidates, r.cpu_seconds, indent);
           },
           py::arg("indent") = 2)
      .def("xml", [](const PyResult& r) { return result_xml(r.result); })
      .def("export", [](const PyResult& r, const std::vector<std::string>& specs, const std::string& output,
                        int max_waypoints) {
             if (r.result.status != SearchStatus::ok) throw InputError("export: the result has no route to export");
             check_exports(r.result.geo.has_value(), specs);
             check_outputs(output, specs);
             return write_outputs(output, output.empty() ? std::string() : result_xml(r.result), exported(r), specs,
                                  max_waypoints, export_options(r));
           }, py::arg("specs"), py::arg("output") = "", py::arg("max_waypoints") = 8)
      .def("render", [](const PyResult& r, const std::string& format) {
        return render_export(exported(r), parse_export_spec(format + ":-").format, export_options(r));
      });

  py::class_<NetcdfMemoryImage, std::shared_ptr<NetcdfMemoryImage>>(m, "MemoryImage")
      .def_property_readonly("name", &NetcdfMemoryImage::name)
      .def_property_readonly("size_bytes", &NetcdfMemoryImage::size_bytes);
  m.def("make_image", &make_image, py::arg("dims"), py::arg("variables"), py::arg("attrs"), py::arg("label"));

  m.def("plan", &plan, py::arg("mission"), py::arg("current"), py::arg("options"), py::arg("progress"));
  m.def("evaluate", &evaluate, py::arg("mission"), py::arg("current"), py::arg("route"), py::arg("waypoints"),
        py::arg("straight"), py::arg("profile"), py::arg("at"), py::arg("guidance"));
  m.def("read_result", [](const std::string& path) {
    PyResult out;
    py::gil_scoped_release release;
    out.result = read_result_xml(path);
    return out;
  }, py::arg("path"));
  m.def("profiles_json", [](const Mission& mission) {
    py::gil_scoped_release release;
    const Planner planner(mission);
    return profiles_json(planner.profiles());
  });
  m.def("sample_json", &sample, py::arg("mission"), py::arg("current"), py::arg("times"), py::arg("nx"), py::arg("ny"),
        py::arg("z_top"), py::arg("z_bottom"));
  m.def("describe_json", [](const std::vector<std::string>& files, const std::map<std::string, std::string>& variables) {
    py::gil_scoped_release release;
    return forecast_description_json(files, variables, 2);
  });
  m.def("describe_text", [](const std::vector<std::string>& files, const std::map<std::string, std::string>& variables) {
    py::gil_scoped_release release;
    return forecast_description_text(files, variables);
  });
}
