// _ftcsim: the Python module's C++ half, as thin as the CLI. The API users see is src/python/ftcsim/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "ftcsim/core/error.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/output/run.hpp"
#include "ftcsim/io/output/version.hpp"

namespace py = pybind11;

namespace {

using ftcsim::io::PreparedRun;

// Set by the Python package: the classes raised for bad input and for a run that diverged.
py::object g_scenario_error, g_diverged_error;

// Holds the samples k = 0, every, 2 every, ... and the last, row after row, as timeseries.csv does.
struct Recorder {
  static constexpr bool kWantsSamples = true;
  Recorder(const ftcsim::Model& model, std::int64_t every_in) : columns(model), every(every_in), last_k(model.steps) {
    data.reserve(static_cast<std::size_t>(model.steps / every + 2) * columns.size());
  }
  void sample(const ftcsim::Sample& s) {
    if (every > 1 && s.k % every != 0 && s.k != last_k) return;
    const std::size_t n = data.size();
    data.resize(n + columns.size());
    columns.row(s, data.data() + n);
  }
  ftcsim::io::TimeseriesColumns columns;
  std::int64_t every, last_k;
  std::vector<double> data;
};

std::shared_ptr<PreparedRun> load(ftcsim::io::Document doc, const std::vector<std::string>& sets) {
  for (const auto& s : sets) doc.apply_set(s);
  return std::make_shared<PreparedRun>(ftcsim::io::prepare(doc, doc.root()));
}

// (summary.json's text, column names, a columns x samples array) or, without the time series, (text, None, None).
py::tuple run(const PreparedRun& prepared, bool timeseries, std::int64_t every) {
  if (every < 1) throw py::value_error("every: must be >= 1 (got " + std::to_string(every) + ")");
  ftcsim::io::RunReport rep;
  rep.scenario_name = prepared.scenario.name;
  rep.scenario_file = prepared.file;
  rep.scenario_sha256 = prepared.sha256;
  rep.scenario = &prepared.scenario;
  rep.model = &prepared.model;
  std::unique_ptr<Recorder> rec;
  {
    py::gil_scoped_release release;
    if (timeseries) {
      rec = std::make_unique<Recorder>(prepared.model, every);
      rep.result = ftcsim::simulate(prepared.model, *rec);
    } else {
      rep.result = ftcsim::simulate(prepared.model);
    }
  }
  if (rep.result.status != ftcsim::RunStatus::ok) {
    PyErr_SetObject(g_diverged_error.ptr(),
                    g_diverged_error(prepared.file + ": " + ftcsim::io::diverged_message(rep.result),
                                     rep.result.fail_step, rep.result.fail_time_s)
                        .ptr());
    throw py::error_already_set();
  }
  const std::string summary = ftcsim::io::summary_json(rep);
  if (!rec) return py::make_tuple(summary, py::none(), py::none());
  const auto m = static_cast<py::ssize_t>(rec->columns.size());
  const auto n = static_cast<py::ssize_t>(rec->data.size()) / m;
  py::array_t<double> cols({m, n});  // one copy: each column contiguous
  auto out = cols.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < m; ++j) out(j, i) = rec->data[static_cast<std::size_t>(i * m + j)];
  return py::make_tuple(summary, rec->columns.names(), cols);
}

}  // namespace

PYBIND11_MODULE(_ftcsim, m) {
  m.doc() = "ftcsim's C++ core and I/O layer; use the ftcsim package (docs/python.md)";
  m.attr("version") = ftcsim::version();
  m.attr("commit") = ftcsim::git_commit();
  m.def("_set_error_classes", [](py::object scenario_error, py::object diverged_error) {
    g_scenario_error = std::move(scenario_error);
    g_diverged_error = std::move(diverged_error);
  });
  // The CLI's one-line message, exactly; the package parses file, line, column and key from it.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ftcsim::io::InputError& e) {
      PyErr_SetObject(g_scenario_error.ptr(), g_scenario_error(e.what()).ptr());
    } catch (const ftcsim::io::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<PreparedRun, std::shared_ptr<PreparedRun>>(m, "PreparedRun")
      .def_readonly("file", &PreparedRun::file)
      .def_readonly("resolved_yaml", &PreparedRun::resolved_yaml)
      .def_readonly("sha256", &PreparedRun::sha256)
      .def_readonly("warnings", &PreparedRun::warnings)
      .def_property_readonly("name", [](const PreparedRun& r) { return r.scenario.name; })
      .def_property_readonly("steps", [](const PreparedRun& r) { return r.model.steps; })
      .def_property_readonly("dt_s", [](const PreparedRun& r) { return r.model.dt_s; });

  m.def("load_file", [](const std::string& path, const std::vector<std::string>& sets) {
    return load(ftcsim::io::Document::load_file(path), sets);
  });
  m.def("load_text", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
    return load(ftcsim::io::Document::load_text(text, source), sets);
  });
  m.def("run", &run, py::arg("prepared"), py::arg("timeseries"), py::arg("every"));
}
