// _ftcsim: the Python module's C++ half, as thin as the CLI. The API users see is src/python/ftcsim/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "ftcsim/core/error.hpp"
#include "ftcsim/core/plugin.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/core/stepper.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/output/run.hpp"
#include "ftcsim/io/output/version.hpp"

namespace py = pybind11;

namespace {

using ftcsim::io::PreparedRun;

// Set by the Python package: the classes raised for bad input and for a run that diverged.
py::object g_scenario_error, g_diverged_error, g_stage_error;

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

// What the allocator's callable reads: read-only numpy arrays that own their memory (a caller may keep one past
// the run), rewritten before every call, and the call in progress (for builtin()). Shared by the plug-in and
// the AllocatorInput handed to the callable.
struct InputState {
  InputState() {
    auto make = [](std::vector<py::ssize_t> shape, double*& data) {
      py::array_t<double> a(shape);
      data = a.mutable_data();
      py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
      return a;
    };
    xi_c = make({3}, xi_c_data);
    BH = make({3, 4}, BH_data);
    Hhat = make({4}, Hhat_data);
    qdot_max = make({4}, qdot_max_data);
    eta = make({3}, eta_data);
  }
  py::array xi_c, BH, Hhat, qdot_max, eta;
  double *xi_c_data, *BH_data, *Hhat_data, *qdot_max_data, *eta_data;  // C-contiguous, BH row-major
  std::int64_t k{0};
  double t_s{0.0};
  const ftcsim::AllocatorCall* call{nullptr};  // during the callable's call only
};

struct AllocatorInput {
  std::shared_ptr<InputState> in;
};

// A Python callable as the allocator (core/plugin.hpp): one AllocatorInput for every call, no Python object made
// per step but the callable's return value.
class PyAllocator final : public ftcsim::AllocatorPlugin {
 public:
  explicit PyAllocator(py::function fn) : fn_(std::move(fn)), in_(std::make_shared<InputState>()) {
    input_ = py::cast(AllocatorInput{in_});
  }
  ftcsim::Vec4 allocate(const ftcsim::AllocatorCall& call) override {
    py::gil_scoped_acquire gil;
    InputState& in = *in_;
    for (int i = 0; i < 3; ++i) in.xi_c_data[i] = call.xi_c(i), in.eta_data[i] = call.eta(i);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) in.BH_data[4 * i + j] = call.BH(i, j);
    for (int j = 0; j < 4; ++j) in.Hhat_data[j] = call.Hhat(j), in.qdot_max_data[j] = call.qdot_max_rad_s(j);
    in.k = call.k;
    in.t_s = call.t_s;
    in.call = &call;
    py::object out;
    try {
      out = fn_(input_);
    } catch (py::error_already_set& e) {
      in.call = nullptr;
      // One line, as every error: the type and the message; the traceback stays on the chained exception.
      std::string what = py::str(e.type().attr("__name__"));
      const std::string text = py::str(e.value());
      if (!text.empty()) what += ": " + text;
      pending_ = std::make_unique<py::error_already_set>(std::move(e));
      throw ftcsim::StageError("allocator", call.k, call.t_s, "the callable raised " + what);
    }
    in.call = nullptr;
    using Array = py::array_t<double, py::array::forcecast>;
    std::optional<Array> a;  // the numbers, when `out` is an array or a list or tuple of numbers
    if (py::isinstance<py::array>(out) || py::isinstance<py::list>(out) || py::isinstance<py::tuple>(out)) {
      Array converted = Array::ensure(out);
      if (converted)
        a = std::move(converted);
      else
        PyErr_Clear();  // not numbers: reported below with its type
    }
    if (!a || a->ndim() != 1 || a->shape(0) != 4) {
      std::string shape = "a " + std::string(py::str(py::type::of(out).attr("__name__")));
      if (a) {
        shape = "shape (";
        for (py::ssize_t i = 0; i < a->ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a->shape(i));
        shape += a->ndim() == 1 ? ",)" : ")";
      }
      throw ftcsim::StageError("allocator", call.k, call.t_s,
                               "the callable returned " + shape + " (expected 4 wheel speeds [rad/s], shape (4,))");
    }
    auto v = a->unchecked<1>();
    return {v(0), v(1), v(2), v(3)};
  }
  // The Python exception behind the last StageError, if one was; taken once.
  std::unique_ptr<py::error_already_set> take_pending() { return std::move(pending_); }

 private:
  py::function fn_;
  std::shared_ptr<InputState> in_;
  py::object input_;
  std::unique_ptr<py::error_already_set> pending_;
};

std::shared_ptr<PreparedRun> load(ftcsim::io::Document doc, const std::vector<std::string>& sets) {
  for (const auto& s : sets) doc.apply_set(s);
  return std::make_shared<PreparedRun>(ftcsim::io::prepare(doc, doc.root()));
}

// A model the core refused for a plug-in or a reset, as the CLI's message located at the file (the key may not be
// in it).
[[noreturn]] void throw_at_file(const PreparedRun& prepared, const ftcsim::ScenarioError& e) {
  throw ftcsim::io::InputError(prepared.file + ": " + ftcsim::io::problem_message(ftcsim::io::field_key(e.field()),
                                                                                  e.problem(), e.got(), e.expected()));
}

ftcsim::io::RunReport report(const PreparedRun& prepared, const ftcsim::Model& model) {
  ftcsim::io::RunReport rep;
  rep.scenario_name = prepared.scenario.name;
  rep.scenario_file = prepared.file;
  rep.scenario_sha256 = prepared.sha256;
  rep.scenario = &prepared.scenario;
  rep.model = &model;
  return rep;
}

[[noreturn]] void throw_diverged(const PreparedRun& prepared, const ftcsim::RunResult& r) {
  PyErr_SetObject(g_diverged_error.ptr(),
                  g_diverged_error(prepared.file + ": " + ftcsim::io::diverged_message(r), r.fail_step, r.fail_time_s).ptr());
  throw py::error_already_set();
}

// (summary.json's text, column names, a columns x samples array) or, without the time series, (text, None, None).
py::tuple run(const PreparedRun& prepared, bool timeseries, std::int64_t every, PyAllocator* allocator) {
  if (every < 1) throw py::value_error("every: must be >= 1 (got " + std::to_string(every) + ")");
  std::optional<ftcsim::Model> plugged;
  if (allocator) {
    try {
      plugged.emplace(ftcsim::use_plugins(prepared.model, allocator));
    } catch (const ftcsim::ScenarioError& e) {
      throw_at_file(prepared, e);
    }
  }
  const ftcsim::Model& model = plugged ? *plugged : prepared.model;
  ftcsim::io::RunReport rep = report(prepared, model);
  std::unique_ptr<Recorder> rec;
  try {
    py::gil_scoped_release release;
    if (timeseries) {
      rec = std::make_unique<Recorder>(model, every);
      rep.result = ftcsim::simulate(model, *rec);
    } else {
      rep.result = ftcsim::simulate(model);
    }
  } catch (const ftcsim::StageError& e) {
    std::unique_ptr<py::error_already_set> cause = allocator ? allocator->take_pending() : nullptr;
    if (cause && cause->matches(PyExc_KeyboardInterrupt)) {  // Ctrl-C in the callable: stop, as Python does
      cause->restore();
      throw py::error_already_set();
    }
    py::object err = g_stage_error(prepared.file + ": " + e.what(), e.stage(), e.k(), e.t_s());
    if (cause) {
      cause->restore();
      py::object type, value, trace;
      PyErr_Fetch(&type.ptr(), &value.ptr(), &trace.ptr());
      PyErr_NormalizeException(&type.ptr(), &value.ptr(), &trace.ptr());
      if (trace) PyException_SetTraceback(value.ptr(), trace.ptr());
      PyException_SetCause(err.ptr(), value.release().ptr());
    }
    PyErr_SetObject(g_stage_error.ptr(), err.ptr());
    throw py::error_already_set();
  }
  if (rep.result.status != ftcsim::RunStatus::ok) throw_diverged(prepared, rep.result);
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

// The step-by-step interface over `lanes` lanes (core/stepper.hpp). Each call returns new arrays: an observation
// kept by the caller is never rewritten.
class Simulator {
 public:
  Simulator(std::shared_ptr<PreparedRun> prepared, std::size_t lanes) : prepared_(std::move(prepared)) {
    if (lanes < 1) throw py::value_error("batch: expected an integer >= 1 (got " + std::to_string(lanes) + ")");
    try {
      stepper_ = std::make_unique<ftcsim::Stepper>(prepared_->model, lanes);
    } catch (const ftcsim::ScenarioError& e) {
      throw_at_file(*prepared_, e);
    }
  }
  std::size_t lanes() const { return stepper_->lanes(); }
  // seeds: one per lane.
  py::dict reset(const std::vector<std::uint64_t>& seeds) {
    if (seeds.size() != lanes())
      throw py::value_error("seed: expected " + std::to_string(lanes()) + " seeds, got " + std::to_string(seeds.size()));
    try {
      for (std::size_t i = 0; i < seeds.size(); ++i) stepper_->reset(i, seeds[i]);
    } catch (const ftcsim::ScenarioError& e) {
      throw_at_file(*prepared_, e);
    }
    return observe();
  }
  py::dict step(const py::array_t<double, py::array::c_style | py::array::forcecast>& qdot) {
    const auto n = static_cast<py::ssize_t>(lanes());
    if (qdot.ndim() != 2 || qdot.shape(0) != n || qdot.shape(1) != 4)
      throw py::value_error("wheel_speeds: expected shape (" + std::to_string(n) + ", 4) [rad/s], got " + shape(qdot));
    Arrays a(n);
    {
      py::gil_scoped_release release;
      stepper_->step(qdot.data(), &a.out);
    }
    return a.dict();
  }
  py::dict observe() const {
    Arrays a(static_cast<py::ssize_t>(lanes()));
    stepper_->observe(a.out);
    return a.dict();
  }
  std::string summary(std::size_t lane) const {
    if (lane >= lanes()) throw py::index_error("lane " + std::to_string(lane) + " of " + std::to_string(lanes()));
    ftcsim::io::RunReport rep = report(*prepared_, stepper_->model());
    rep.result = stepper_->result(lane);
    if (!stepper_->done(lane)) {
      const ftcsim::Observation o = stepper_->observe(lane);
      throw py::value_error("summary: the run is not over (k = " + std::to_string(o.k) + " of N = " +
                            std::to_string(stepper_->model().steps) + ")");
    }
    if (rep.result.status != ftcsim::RunStatus::ok) throw_diverged(*prepared_, rep.result);
    return ftcsim::io::summary_json(rep);
  }

 private:
  static std::string shape(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }
  struct Arrays {
    explicit Arrays(py::ssize_t n)
        : k(n), t_s(n), eta({n, py::ssize_t{3}}), eta_meas({n, py::ssize_t{3}}), eta_d({n, py::ssize_t{3}}),
          H({n, py::ssize_t{4}}), Hhat({n, py::ssize_t{4}}), omega({n, py::ssize_t{4}}), omega_meas({n, py::ssize_t{4}}),
          done(n), diverged(n) {
      out = {k.mutable_data(),     t_s.mutable_data(),        eta.mutable_data(),  eta_meas.mutable_data(),
             eta_d.mutable_data(), H.mutable_data(),          Hhat.mutable_data(), omega.mutable_data(),
             omega_meas.mutable_data(), done.mutable_data(), diverged.mutable_data()};
    }
    py::dict dict() const {
      py::dict d;
      d["k"] = k, d["t_s"] = t_s, d["eta"] = eta, d["eta_meas"] = eta_meas, d["eta_d"] = eta_d, d["H"] = H;
      d["Hhat"] = Hhat, d["omega"] = omega, d["omega_meas"] = omega_meas, d["done"] = done, d["diverged"] = diverged;
      return d;
    }
    py::array_t<std::int64_t> k;
    py::array_t<double> t_s, eta, eta_meas, eta_d, H, Hhat, omega, omega_meas;
    py::array_t<bool> done, diverged;
    ftcsim::ObservationArrays out;
  };
  std::shared_ptr<PreparedRun> prepared_;
  std::unique_ptr<ftcsim::Stepper> stepper_;
};

// A sweep on its own thread and `jobs` workers, so that the interpreter's main thread can wait in short slices
// and take Ctrl-C: cancel() makes the next outcome stop the sweep, and the cases in flight finish first.
class SweepJob {
 public:
  SweepJob(ftcsim::io::Sweep sweep, unsigned jobs) : sweep_(std::move(sweep)) {
    ftcsim::io::SweepOptions opt;
    opt.jobs = jobs ? jobs : std::max(1u, std::thread::hardware_concurrency());
    thread_ = std::thread([this, opt] {
      try {
        ftcsim::io::run_cases(sweep_, opt, 0, [this](ftcsim::io::CaseOutcome&& o) {
          if (cancel_) throw Cancelled{};
          outcomes_.push_back(std::move(o));
        });
      } catch (const Cancelled&) {
        cancelled_ = true;
      } catch (...) {
        error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu_);
      done_ = true;
      cv_.notify_all();
    });
  }
  ~SweepJob() {  // the worker never takes the interpreter lock: joining under it cannot deadlock
    cancel_ = true;
    if (thread_.joinable()) thread_.join();
  }
  // Waits up to timeout_s (< 0: until done) with the interpreter lock released; true when the sweep is over.
  bool wait(double timeout_s) {
    py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(mu_);
    if (timeout_s < 0)
      cv_.wait(lock, [this] { return done_; });
    else
      cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return done_; });
    return done_;
  }
  void cancel() { cancel_ = true; }
  // (runs.csv's text, groups.csv's text or None): what `ftcsim sweep --out DIR` writes there.
  py::tuple result() {
    wait(-1);
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(error_);
    if (cancelled_) throw std::runtime_error("the sweep was cancelled");
    std::string runs = ftcsim::io::runs_csv(sweep_, outcomes_);
    std::string groups;
    bool grouped = false;
    {
      py::gil_scoped_release release;
      // groups.csv is computed from a runs.csv file, as the CLI's is (bounded memory for large sweeps).
      std::string tmp = (std::filesystem::temp_directory_path() / "ftcsim-runs-XXXXXX").string();
      const int fd = mkstemp(tmp.data());
      if (fd < 0) throw ftcsim::io::OutputError("cannot create a temporary file in " + tmp);
      std::FILE* f = fdopen(fd, "w");
      const bool written = f && std::fwrite(runs.data(), 1, runs.size(), f) == runs.size();
      const bool closed = f ? std::fclose(f) == 0 : close(fd) == 0;
      try {
        if (!written || !closed) throw ftcsim::io::OutputError("cannot write the temporary file " + tmp);
        grouped = ftcsim::io::write_groups_csv(tmp, [&groups](std::string_view line) { groups.append(line); });
      } catch (...) {
        std::remove(tmp.c_str());
        throw;
      }
      std::remove(tmp.c_str());
    }
    return py::make_tuple(runs, grouped ? py::object(py::str(groups)) : py::object(py::none()));
  }
  std::vector<std::string> warnings() const { return sweep_.warnings; }
  std::size_t cases() const { return sweep_.case_count; }

 private:
  struct Cancelled {};
  ftcsim::io::Sweep sweep_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_{false}, cancelled_{false};
  std::atomic<bool> cancel_{false};
  std::exception_ptr error_;
  std::vector<ftcsim::io::CaseOutcome> outcomes_;
};

}  // namespace

PYBIND11_MODULE(_ftcsim, m) {
  m.doc() = "ftcsim's C++ core and I/O layer; use the ftcsim package (docs/python.md)";
  m.attr("version") = ftcsim::version();
  m.attr("commit") = ftcsim::git_commit();
  m.attr("benchmark_dir") = FTCSIM_BENCHMARK_DIR;  // the source tree's scenarios/benchmark/
  m.def("_set_error_classes", [](py::object scenario_error, py::object diverged_error, py::object stage_error) {
    g_scenario_error = std::move(scenario_error);
    g_diverged_error = std::move(diverged_error);
    g_stage_error = std::move(stage_error);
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
      .def_property_readonly("dt_s", [](const PreparedRun& r) { return r.model.dt_s; })
      .def_property_readonly("seed", [](const PreparedRun& r) { return r.model.seed; });

  m.def("load_file", [](const std::string& path, const std::vector<std::string>& sets) {
    return load(ftcsim::io::Document::load_file(path), sets);
  });
  m.def("load_text", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
    return load(ftcsim::io::Document::load_text(text, source), sets);
  });
  m.def("run", &run, py::arg("prepared"), py::arg("timeseries"), py::arg("every"), py::arg("allocator").none(true));

  py::class_<PyAllocator>(m, "PyAllocator").def(py::init<py::function>());
  // What an allocator plug-in receives (docs/python.md, "Plug-in stages"); its arrays are read-only views,
  // rewritten before each call.
  py::class_<AllocatorInput>(m, "AllocatorInput")
      .def_property_readonly("k", [](const AllocatorInput& a) { return a.in->k; })
      .def_property_readonly("t_s", [](const AllocatorInput& a) { return a.in->t_s; })
      .def_property_readonly("xi_c", [](const AllocatorInput& a) { return a.in->xi_c; })
      .def_property_readonly("BH", [](const AllocatorInput& a) { return a.in->BH; })
      .def_property_readonly("Hhat", [](const AllocatorInput& a) { return a.in->Hhat; })
      .def_property_readonly("qdot_max", [](const AllocatorInput& a) { return a.in->qdot_max; })
      .def_property_readonly("eta", [](const AllocatorInput& a) { return a.in->eta; })
      .def("builtin", [](const AllocatorInput& a) {
        if (!a.in->call) throw py::value_error("builtin(): only during the allocator's call");
        const ftcsim::Vec4 q = a.in->call->builtin();
        py::array_t<double> out(4);
        for (int i = 0; i < 4; ++i) out.mutable_at(i) = q(i);
        return out;
      });

  py::class_<Simulator>(m, "Simulator")
      .def(py::init<std::shared_ptr<PreparedRun>, std::size_t>())
      .def_property_readonly("lanes", &Simulator::lanes)
      .def("reset", &Simulator::reset)
      .def("step", &Simulator::step)
      .def("observe", &Simulator::observe)
      .def("summary", &Simulator::summary);

  py::class_<SweepJob>(m, "SweepJob")
      .def("wait", &SweepJob::wait)
      .def("cancel", &SweepJob::cancel)
      .def("result", &SweepJob::result)
      .def_property_readonly("warnings", &SweepJob::warnings)
      .def_property_readonly("cases", &SweepJob::cases);
  m.def("sweep_file", [](const std::string& path, const std::vector<std::string>& sets, unsigned jobs) {
    return std::make_unique<SweepJob>(ftcsim::io::load_sweep(path, sets), jobs);
  });
  m.def("sweep_text",
        [](const std::string& text, const std::string& source, const std::vector<std::string>& sets, unsigned jobs) {
          return std::make_unique<SweepJob>(
              ftcsim::io::load_sweep(ftcsim::io::Document::load_text(text, source), source, sets), jobs);
        });
}
