// rvmedial._core: the library's calls for the Python package (src/python/rvmedial/), which
// adds the keyword arguments, result classes and tables. Each call releases the GIL while the
// library computes; a progress callback runs on the caller's thread (python/progress.hpp).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/task_arena.h>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"
#include "io/phases.hpp"
#include "io/vtp_edit.hpp"
#include "pipeline/options.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/run.hpp"
#include "python/convert.hpp"
#include "python/progress.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace rvmedial::python {
namespace {

// The options as CLI11 parses them for `rvmedial run` (pipeline/options.hpp); `cycle` adds
// those of a whole run to those of one phase. ParameterError with CLI11's message.
pipeline::RunRequest parse_options(const std::vector<std::string>& args, bool cycle) {
  CLI::App app("rvmedial");
  pipeline::RunRequest r;
  cycle ? pipeline::add_run_options(app, r) : pipeline::add_phase_options(app, r);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them so
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw ParameterError(e.what());
  }
  return r;
}

// What the package documents and checks keyword arguments against: one dict per option.
py::list options(bool cycle) {
  CLI::App app("rvmedial");
  pipeline::RunRequest r;
  cycle ? pipeline::add_run_options(app, r) : pipeline::add_phase_options(app, r);
  py::list out;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_lnames().empty() || o->get_lnames().front() == "help") continue;
    py::dict d;
    d["option"] = "--" + o->get_lnames().front();
    d["flag"] = o->get_type_size_max() == 0 || o->get_type_name().empty();
    d["multiple"] = o->get_expected_max() > 1;
    d["type"] = o->get_type_name();
    d["default"] = o->get_default_str();
    d["description"] = o->get_description();
    out.append(d);
  }
  return out;
}

py::dict phase_dict(const pipeline::PhaseOutputs& o) {
  py::dict d;
  d["report"] = to_python(o.report);
  d["scaffold_graph"] = to_python(o.scaffold_graph);
  d["surface"] = to_python(o.surface);
  d["medial"] = to_python(o.medial);
  d["scaffold"] = to_python(o.scaffold);
  d["notes"] = o.notes;
  return d;
}

// One phase through every stage in an arena of `threads` (0: all cores), without the GIL.
// "seconds": the library's time for the call (`earlier`, reading or cropping, and this), so
// that the binding's own cost is the rest of the call's time (scripts/bench-python.sh).
py::dict compute_phase(io::PhaseData phase, const pipeline::RunRequest& request, int threads,
                       Progress& progress, double earlier) {
  pipeline::PhaseOutputs out;
  double seconds = 0;
  progress.run([&] {
    Stopwatch clock;
    const pipeline::RunParams params = pipeline::resolved_params(request);
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
      out = pipeline::run_phase(std::move(phase), params, [&](const char* stage) {
        progress.post({"stage", {{"phase", 0}, {"stage", std::string(stage)}}});
      });
    });
    seconds = clock.seconds();
  });
  py::dict d = phase_dict(out);
  d["seconds"] = earlier + seconds;
  return d;
}

py::dict run_phase_labels(py::array_t<std::int32_t, py::array::c_style> voxels,
                          std::array<double, 3> spacing, std::array<double, 3> origin,
                          std::array<double, 9> direction, const std::string& source,
                          const std::vector<std::string>& args, int threads, py::object callback) {
  if (voxels.ndim() != 3) throw py::value_error("labels must be a 3D array");
  const pipeline::RunRequest request = parse_options(args, false);
  LabelImage full;
  // The array is indexed [k, j, i] here (i fastest, as LabelImage stores voxels).
  for (int a = 0; a < 3; ++a)
    full.size[static_cast<std::size_t>(a)] = static_cast<int>(voxels.shape(2 - a));
  full.spacing = spacing;
  full.origin = origin;
  full.direction = direction;
  full.voxels.assign(voxels.data(), voxels.data() + voxels.size());
  Progress progress(std::move(callback));
  Stopwatch clock;
  io::PhaseData phase = io::label_phase(full, source);
  return compute_phase(std::move(phase), request, threads, progress, clock.seconds());
}

py::dict run_phase_file(const fs::path& path, int phase, const std::vector<std::string>& args,
                        int threads, py::object callback) {
  const pipeline::RunRequest request = parse_options(args, false);
  std::vector<io::PhaseData> phases;
  double read_seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    phases = io::read_phases(path, request.read);
    read_seconds = clock.seconds();
  }
  if (phase < 0 || phase >= static_cast<int>(phases.size()))
    throw ParameterError(path.string() + ": holds " + std::to_string(phases.size()) +
                         " phase(s); phase " + std::to_string(phase) +
                         " does not exist (phases count from 0; rvmedial.run runs them all)");
  Progress progress(std::move(callback));
  return compute_phase(std::move(phases[static_cast<std::size_t>(phase)]), request, threads,
                       progress, read_seconds);
}

py::dict run(const std::vector<std::string>& inputs, const fs::path& outdir,
             const std::vector<std::string>& args, py::object callback) {
  pipeline::RunRequest request = parse_options(args, true);
  request.inputs = inputs;
  request.outdir = outdir;
  Progress progress(std::move(callback));
  pipeline::RunObserver observer;
  // Every stage's start posts (or only checks, without a callback): where an interruption
  // stops the run.
  observer.stage = [&](int phase, const char* stage) {
    progress.post({"stage", {{"phase", phase}, {"stage", std::string(stage)}}});
  };
  if (progress.active()) {
    observer.start = [&](int phases) { progress.post({"start", {{"phases", phases}}}); };
    observer.done = [&](const pipeline::PhaseResult& r, double seconds) {
      ProgressEvent::Value error;
      if (!r.error.empty()) error = r.error;
      progress.post({"done", {{"phase", r.index}, {"seconds", seconds}, {"error", error}}});
    };
    observer.warning = [&](const std::string& text) {
      progress.post({"warning", {{"message", text}}});
    };
  }
  pipeline::RunOutcome out;
  progress.run([&] { out = pipeline::run(request, observer); });
  py::dict d;
  py::list errors;
  for (const pipeline::PhaseResult& r : out.phases)
    errors.append(r.error.empty() ? py::object(py::none()) : py::str(r.error));
  d["errors"] = errors;
  d["failed"] = out.failed;
  d["untracked"] = out.untracked;
  d["threads"] = out.threads;
  d["parameter_error"] = out.parameter_error;
  d["internal_error"] = out.internal_error;
  d["report_written"] = out.report_written;
  d["seconds"] = out.seconds;
  return d;
}

py::dict read_vtp(const fs::path& path) {
  io::VtpData data;
  {
    py::gil_scoped_release release;
    data = io::read_vtp(path);
  }
  try {
    return to_python(data);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

// rvmedial.Error and its subclasses, each also a subclass of the Python exception a caller
// expects (ValueError for inputs and parameters, OSError for outputs).
void register_errors(py::module_& m) {
  static py::handle base = PyErr_NewExceptionWithDoc(
      "rvmedial.Error", "Base of every rvmedial error; its message is meant for the user.",
      PyExc_Exception, nullptr);
  auto make = [&](const char* name, const char* doc, PyObject* also) {
    py::tuple bases = py::make_tuple(base, py::handle(also));
    return py::handle(PyErr_NewExceptionWithDoc(name, doc, bases.ptr(), nullptr));
  };
  static py::handle input =
      make("rvmedial.InputError", "An input cannot be used (unreadable file, empty label...).",
           PyExc_ValueError);
  static py::handle parameter =
      make("rvmedial.ParameterError", "A parameter is out of range or unknown.", PyExc_ValueError);
  static py::handle output =
      make("rvmedial.OutputError", "An output cannot be written.", PyExc_OSError);
  static py::handle internal =
      make("rvmedial.InternalError", "A promise of rvmedial broke: a bug to report.",
           PyExc_RuntimeError);
  auto object = [](py::handle h) { return py::reinterpret_borrow<py::object>(h); };
  m.attr("Error") = object(base);
  m.attr("InputError") = object(input);
  m.attr("ParameterError") = object(parameter);
  m.attr("OutputError") = object(output);
  m.attr("InternalError") = object(internal);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input.ptr(), e.what());
    } catch (const ParameterError& e) {
      PyErr_SetString(parameter.ptr(), e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(output.ptr(), e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(internal.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(base.ptr(), e.what());
    }
  });
}

}  // namespace
}  // namespace rvmedial::python

PYBIND11_MODULE(_core, m) {
  using namespace rvmedial::python;
  m.doc() = "rvmedial's library calls (use the rvmedial package, not this module)";
  m.attr("version") = RVMEDIAL_VERSION;
  rvmedial::io::silence_vtk_output();
  rvmedial::io::silence_itk_output();
  register_errors(m);
  m.def("options", &options, py::arg("cycle"));
  m.def("run_phase_labels", &run_phase_labels, py::arg("voxels"), py::arg("spacing"),
        py::arg("origin"), py::arg("direction"), py::arg("source"), py::arg("args"),
        py::arg("threads"), py::arg("progress"));
  m.def("run_phase_file", &run_phase_file, py::arg("path"), py::arg("phase"), py::arg("args"),
        py::arg("threads"), py::arg("progress"));
  m.def("run", &run, py::arg("inputs"), py::arg("output_dir"), py::arg("args"),
        py::arg("progress"));
  m.def("read_vtp", &read_vtp, py::arg("path"));
}
