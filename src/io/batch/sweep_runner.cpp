// Running a shard's cases on worker threads, their outcomes handed on in case order.
#include <pthread.h>

#include <condition_variable>
#include <csignal>
#include <exception>
#include <mutex>
#include <thread>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/outputs.hpp"
#include "ftcsim/io/batch/sweep.hpp"
#include "sweep_internal.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using namespace detail;

void run_cases(const Sweep& sw, const SweepOptions& opt, std::size_t first,
               const std::function<void(CaseOutcome&&)>& sink) {
  const std::size_t n_cases = shard_size(sw.case_count, opt.shard);
  const unsigned jobs =
      std::max(1u, std::min<unsigned>(opt.jobs, static_cast<unsigned>(std::max<std::size_t>(n_cases - std::min(first, n_cases), 1))));
  // Outcomes reach the sink in case order through a window of at most `window` cases: a worker does not start
  // a case that far ahead of the oldest unfinished one, so memory does not grow with the sweep.
  const std::size_t window = std::max(limits::kCaseWindowMin, limits::kCaseWindowPerThread * static_cast<std::size_t>(jobs));
  std::mutex m;
  std::condition_variable cv;
  std::map<std::size_t, CaseOutcome> ready;
  std::size_t next = first, emitted = first, done = first;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      std::size_t n;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return error || next >= n_cases || next < emitted + window; });
        if (error || next >= n_cases) return;
        n = next++;
      }
      CaseOutcome out;
      try {
        const SweepCase c = sw.case_at(shard_case(opt.shard, n));
        const Prepared p = prepare_case(sw, c);
        if (!p.run) {
          out = outcome_of(sw, c, p, nullptr);
        } else {
          RunOutputs ro;
          if (opt.per_run_dir) {
            ro.out_dir = (fs::path(*opt.per_run_dir) / "cases" / fmt::format("{:06}", c.index)).string();
            ro.timeseries = opt.timeseries;
          }
          const RunReport rep = execute(*p.run, ro);
          out = outcome_of(sw, c, p, &rep);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        cv.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(m);
      if (error) return;
      ready.emplace(n, std::move(out));
      try {
        for (auto it = ready.begin(); it != ready.end() && it->first == emitted; it = ready.erase(it), ++emitted)
          sink(std::move(it->second));
      } catch (...) {
        error = std::current_exception();
      }
      ++done;
      if (opt.progress) opt.progress(done, n_cases);
      cv.notify_all();
    }
  };
  // The workers block SIGINT and SIGTERM, so the signal handler runs on this thread, which only waits and
  // never holds a file half-created (docs/robustness.md).
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < jobs; ++t) pool.emplace_back(worker);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::vector<CaseOutcome> run_sweep(const Sweep& sw, const SweepOptions& opt) {
  std::vector<CaseOutcome> out;
  run_cases(sw, opt, 0, [&](CaseOutcome&& o) { out.push_back(std::move(o)); });
  return out;
}

}  // namespace ftcsim::io
