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

// A read-only float64 array that owns its memory (a caller may keep it past the run), and its data to rewrite.
py::array read_only(std::vector<py::ssize_t> shape, double*& data) {
  py::array_t<double> a(shape);
  data = a.mutable_data();
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <int N>
void put(double* data, const Eigen::Matrix<double, N, 1>& v) {
  for (int i = 0; i < N; ++i) data[i] = v(i);
}

void put(double* data, const ftcsim::Mat34& m) {  // row-major
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) data[4 * i + j] = m(i, j);
}

// What the allocator's callable reads: arrays rewritten before every call, and the call in progress (for
// builtin()). Shared by the plug-in and the AllocatorInput handed to the callable.
struct InputState {
  InputState()
      : xi_c(read_only({3}, xi_c_data)), BH(read_only({3, 4}, BH_data)), Hhat(read_only({4}, Hhat_data)),
        qdot_max(read_only({4}, qdot_max_data)), eta(read_only({3}, eta_data)) {}
  double *xi_c_data, *BH_data, *Hhat_data, *qdot_max_data, *eta_data;  // C-contiguous, BH row-major
  py::array xi_c, BH, Hhat, qdot_max, eta;
  std::int64_t k{0};
  double t_s{0.0};
  const ftcsim::AllocatorCall* call{nullptr};  // during the callable's call only
};

struct AllocatorInput {
  std::shared_ptr<InputState> in;
};

// What the controller's callable reads.
struct ControllerInput {
  ControllerInput()
      : eta(read_only({3}, eta_data)), eta_d(read_only({3}, eta_d_data)), eta_d_dot(read_only({3}, eta_d_dot_data)),
        Hhat(read_only({4}, Hhat_data)), BH(read_only({3, 4}, BH_data)), xi_c_builtin(read_only({3}, xi_c_builtin_data)) {}
  double *eta_data, *eta_d_data, *eta_d_dot_data, *Hhat_data, *BH_data, *xi_c_builtin_data;
  py::array eta, eta_d, eta_d_dot, Hhat, BH, xi_c_builtin;
  std::int64_t k{0};
  double t_s{0.0}, psi_c{0.0};
};

// What the estimator's callable reads.
struct EstimatorInput {
  EstimatorInput()
      : m(read_only({4}, m_data)), omega_meas(read_only({4}, omega_meas_data)), tau_meas(read_only({4}, tau_meas_data)),
        B(read_only({3, 4}, B_data)), Hhat(read_only({4}, Hhat_data)), Hhat_builtin(read_only({4}, Hhat_builtin_data)),
        lambda_hat_builtin(read_only({4}, lambda_hat_builtin_data)) {}
  double *m_data, *omega_meas_data, *tau_meas_data, *B_data, *Hhat_data, *Hhat_builtin_data, *lambda_hat_builtin_data;
  py::array m, omega_meas, tau_meas, B, Hhat, Hhat_builtin, lambda_hat_builtin;
  std::int64_t k{0};
  double t_s{0.0}, dt_s{0.0};
};

// A Python callable as a plug-in stage (core/plugin.hpp): one input object for every call, no Python object made
// per step but the callable's return value. The Python exception behind a StageError is kept for its cause.
class PyStage {
 public:
  PyStage(py::function fn, const char* stage) : fn_(std::move(fn)), stage_(stage) {}
  // Taken once.
  std::unique_ptr<py::error_already_set> take_pending() { return std::move(pending_); }

 protected:
  // fn(input) as N numbers; `expected` says what they are.
  template <int N>
  Eigen::Matrix<double, N, 1> call(const py::object& input, std::int64_t k, double t_s, const char* expected) {
    py::object out;
    try {
      out = fn_(input);
    } catch (py::error_already_set& e) {
      // One line, as every error: the type and the message; the traceback stays on the chained exception.
      std::string what = py::str(e.type().attr("__name__"));
      const std::string text = py::str(e.value());
      if (!text.empty()) what += ": " + text;
      pending_ = std::make_unique<py::error_already_set>(std::move(e));
      throw ftcsim::StageError(stage_, k, t_s, "the callable raised " + what);
    }
    using Array = py::array_t<double, py::array::forcecast>;
    std::optional<Array> a;  // the numbers, when `out` is an array or a list or tuple of numbers
    if (py::isinstance<py::array>(out) || py::isinstance<py::list>(out) || py::isinstance<py::tuple>(out)) {
      Array converted = Array::ensure(out);
      if (converted)
        a = std::move(converted);
      else
        PyErr_Clear();  // not numbers: reported below with its type
    }
    if (!a || a->ndim() != 1 || a->shape(0) != N) {
      std::string shape = "a " + std::string(py::str(py::type::of(out).attr("__name__")));
      if (a) {
        shape = "shape (";
        for (py::ssize_t i = 0; i < a->ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a->shape(i));
        shape += a->ndim() == 1 ? ",)" : ")";
      }
      throw ftcsim::StageError(stage_, k, t_s, "the callable returned " + shape + " (expected " + expected + ")");
    }
    auto v = a->unchecked<1>();
    Eigen::Matrix<double, N, 1> r;
    for (int i = 0; i < N; ++i) r(i) = v(i);
    return r;
  }

 private:
  py::function fn_;
  const char* stage_;
  std::unique_ptr<py::error_already_set> pending_;
};

class PyAllocator final : public ftcsim::AllocatorPlugin, public PyStage {
 public:
  explicit PyAllocator(py::function fn) : PyStage(std::move(fn), "allocator"), in_(std::make_shared<InputState>()) {
    input_ = py::cast(AllocatorInput{in_});
  }
  ftcsim::Vec4 allocate(const ftcsim::AllocatorCall& c) override {
    py::gil_scoped_acquire gil;
    InputState& in = *in_;
    put<3>(in.xi_c_data, c.xi_c);
    put<3>(in.eta_data, c.eta);
    put(in.BH_data, c.BH);
    put<4>(in.Hhat_data, c.Hhat);
    put<4>(in.qdot_max_data, c.qdot_max_rad_s);
    in.k = c.k;
    in.t_s = c.t_s;
    in.call = &c;
    struct Clear {
      InputState& in;
      ~Clear() { in.call = nullptr; }
    } clear{in};
    return call<4>(input_, c.k, c.t_s, "4 wheel speeds [rad/s], shape (4,)");
  }

 private:
  std::shared_ptr<InputState> in_;
  py::object input_;
};

class PyController final : public ftcsim::ControllerPlugin, public PyStage {
 public:
  explicit PyController(py::function fn) : PyStage(std::move(fn), "controller"), in_(std::make_shared<ControllerInput>()) {
    input_ = py::cast(in_);
  }
  ftcsim::Twist control(const ftcsim::ControllerCall& c) override {
    py::gil_scoped_acquire gil;
    ControllerInput& in = *in_;
    put<3>(in.eta_data, c.eta);
    put<3>(in.eta_d_data, c.eta_d);
    put<3>(in.eta_d_dot_data, c.eta_d_dot);
    put<4>(in.Hhat_data, c.Hhat);
    put(in.BH_data, c.BH);
    put<3>(in.xi_c_builtin_data, c.xi_c_builtin);
    in.k = c.k;
    in.t_s = c.t_s;
    in.psi_c = c.psi_c_rad;
    return ftcsim::Twist(call<3>(input_, c.k, c.t_s, "the twist [u m/s, v m/s, r rad/s], shape (3,)"));
  }

 private:
  std::shared_ptr<ControllerInput> in_;
  py::object input_;
};

class PyEstimator final : public ftcsim::EstimatorPlugin, public PyStage {
 public:
  explicit PyEstimator(py::function fn) : PyStage(std::move(fn), "estimator"), in_(std::make_shared<EstimatorInput>()) {
    input_ = py::cast(in_);
  }
  ftcsim::Vec4 estimate(const ftcsim::EstimatorCall& c) override {
    py::gil_scoped_acquire gil;
    EstimatorInput& in = *in_;
    put<4>(in.m_data, c.m);
    put<4>(in.omega_meas_data, c.omega_meas);
    put<4>(in.tau_meas_data, c.tau_meas);
    put(in.B_data, c.B);
    put<4>(in.Hhat_data, c.Hhat);
    put<4>(in.Hhat_builtin_data, c.Hhat_builtin);
    put<4>(in.lambda_hat_builtin_data, c.lambda_hat_builtin);
    in.k = c.k;
    in.t_s = c.t_s;
    in.dt_s = c.dt_s;
    return call<4>(input_, c.k, c.t_s, "4 known healths in 0..1, shape (4,)");
  }

 private:
  std::shared_ptr<EstimatorInput> in_;
  py::object input_;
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
py::tuple run(const PreparedRun& prepared, bool timeseries, std::int64_t every, PyAllocator* allocator,
              PyController* controller, PyEstimator* estimator) {
  if (every < 1) throw py::value_error("every: must be >= 1 (got " + std::to_string(every) + ")");
  std::optional<ftcsim::Model> plugged;
  if (allocator || controller || estimator) {
    try {
      plugged.emplace(ftcsim::use_plugins(prepared.model, ftcsim::Plugins{allocator, controller, estimator}));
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
    std::unique_ptr<py::error_already_set> cause;
    for (PyStage* stage : {static_cast<PyStage*>(allocator), static_cast<PyStage*>(controller), static_cast<PyStage*>(estimator)})
      if (stage && !cause) cause = stage->take_pending();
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
// kept by the caller is never rewritten. step() runs without the interpreter lock, so a mutex keeps two threads
// from stepping (or reading) one Simulator at once; it is never held while the interpreter lock is awaited.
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
  // Lane which[i] with seeds[i]; every lane checked before any is reset.
  py::dict reset(const std::vector<std::size_t>& which, const std::vector<std::uint64_t>& seeds) {
    if (seeds.size() != which.size())
      throw py::value_error("seed: expected " + std::to_string(which.size()) + " seeds, got " + std::to_string(seeds.size()));
    for (std::size_t lane : which)
      if (lane >= lanes()) throw py::index_error("lanes: lane " + std::to_string(lane) + " of " + std::to_string(lanes()));
    try {
      std::lock_guard<std::mutex> lock(mu_);
      for (std::size_t i = 0; i < seeds.size(); ++i) stepper_->reset(which[i], seeds[i]);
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
      std::lock_guard<std::mutex> lock(mu_);
      stepper_->step(qdot.data(), &a.out);
    }
    return a.dict();
  }
  py::dict observe() const {
    Arrays a(static_cast<py::ssize_t>(lanes()));
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mu_);
      stepper_->observe(a.out);
    }
    return a.dict();
  }
  std::string summary(std::size_t lane) const {
    if (lane >= lanes()) throw py::index_error("lane " + std::to_string(lane) + " of " + std::to_string(lanes()));
    std::lock_guard<std::mutex> lock(mu_);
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
  mutable std::mutex mu_;
};

// Worker threads of a sweep: 0 is all cores, as in the CLI.
unsigned sweep_jobs(unsigned jobs) { return jobs ? jobs : std::max(1u, std::thread::hardware_concurrency()); }

// A sweep on its own thread and `jobs` workers, so that the interpreter's main thread can wait in short slices
// and take Ctrl-C: cancel() makes the next outcome stop the sweep, and the cases in flight finish first.
class SweepJob {
 public:
  // batch: "exact", "fast" or "off", as `ftcsim sweep --batch` (checked by the Python side).
  SweepJob(ftcsim::io::Sweep sweep, unsigned jobs, const std::string& batch) : sweep_(std::move(sweep)) {
    ftcsim::io::SweepOptions opt;
    opt.jobs = sweep_jobs(jobs);
    if (batch != "exact" && batch != "fast" && batch != "off")
      throw std::invalid_argument("batch: expected 'exact', 'fast' or 'off', got '" + batch + "'");
    opt.batch = batch != "off";
    opt.batch_options.sincos = batch == "fast" ? ftcsim::BatchSinCos::polynomial : ftcsim::BatchSinCos::libm;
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
  m.def("run", &run, py::arg("prepared"), py::arg("timeseries"), py::arg("every"), py::arg("allocator").none(true),
        py::arg("controller").none(true), py::arg("estimator").none(true));

  py::class_<PyAllocator>(m, "PyAllocator").def(py::init<py::function>());
  py::class_<PyController>(m, "PyController").def(py::init<py::function>());
  py::class_<PyEstimator>(m, "PyEstimator").def(py::init<py::function>());
  // What a controller plug-in receives (docs/python.md, "Plug-in stages"): read-only arrays rewritten each call.
  py::class_<ControllerInput, std::shared_ptr<ControllerInput>>(m, "ControllerInput")
      .def_readonly("k", &ControllerInput::k)
      .def_readonly("t_s", &ControllerInput::t_s)
      .def_readonly("eta", &ControllerInput::eta)
      .def_readonly("eta_d", &ControllerInput::eta_d)
      .def_readonly("eta_d_dot", &ControllerInput::eta_d_dot)
      .def_readonly("psi_c", &ControllerInput::psi_c)
      .def_readonly("Hhat", &ControllerInput::Hhat)
      .def_readonly("BH", &ControllerInput::BH)
      .def_readonly("xi_c_builtin", &ControllerInput::xi_c_builtin);
  // What an estimator plug-in receives.
  py::class_<EstimatorInput, std::shared_ptr<EstimatorInput>>(m, "EstimatorInput")
      .def_readonly("k", &EstimatorInput::k)
      .def_readonly("t_s", &EstimatorInput::t_s)
      .def_readonly("dt_s", &EstimatorInput::dt_s)
      .def_readonly("m", &EstimatorInput::m)
      .def_readonly("omega_meas", &EstimatorInput::omega_meas)
      .def_readonly("tau_meas", &EstimatorInput::tau_meas)
      .def_readonly("B", &EstimatorInput::B)
      .def_readonly("Hhat", &EstimatorInput::Hhat)
      .def_readonly("Hhat_builtin", &EstimatorInput::Hhat_builtin)
      .def_readonly("lambda_hat_builtin", &EstimatorInput::lambda_hat_builtin);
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
  // The grid's values are read on the jobs threads too, with the interpreter lock released.
  m.def("sweep_file",
        [](const std::string& path, const std::vector<std::string>& sets, unsigned jobs, const std::string& batch) {
          ftcsim::io::Sweep sw = [&] {
            py::gil_scoped_release release;
            return ftcsim::io::load_sweep(path, sets, sweep_jobs(jobs));
          }();
          return std::make_unique<SweepJob>(std::move(sw), jobs, batch);
        });
  m.def("sweep_text", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets,
                         unsigned jobs, const std::string& batch) {
    ftcsim::io::Sweep sw = [&] {
      py::gil_scoped_release release;
      return ftcsim::io::load_sweep(ftcsim::io::Document::load_text(text, source), source, sets, sweep_jobs(jobs));
    }();
    return std::make_unique<SweepJob>(std::move(sw), jobs, batch);
  });
}
