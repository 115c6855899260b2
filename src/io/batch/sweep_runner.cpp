// Running a shard's cases on worker threads, their outcomes handed on in case order.
#include <pthread.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <mutex>
#include <thread>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <system_error>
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

namespace {

// Cases n0..n1-1 of the shard, their outcomes in outs: prepared one by one, the runs without a time series
// stepped together (simulate_batch runs alone what cannot share a pack), then written one by one.
void run_chunk(const Sweep& sw, const SweepOptions& opt, std::size_t n0, std::size_t n1, std::vector<CaseOutcome>& outs,
               CaseMemo& memo) {
  struct Item {
    SweepCase c;
    Prepared p;
    RunOutputs ro;
    std::size_t slot{SIZE_MAX};  // index into the batch's results, or none
  };
  std::vector<Item> items;
  items.reserve(n1 - n0);
  std::size_t batched = 0;
  for (std::size_t n = n0; n < n1; ++n) {
    Item it{sw.case_at(shard_case(opt.shard, n)), {}, {}};
    it.p = prepare_case(sw, it.c, &memo);
    if (it.p.run) {
      if (opt.per_run_dir) {
        it.ro.out_dir = (fs::path(*opt.per_run_dir) / "cases" / fmt::format("{:06}", it.c.index)).string();
        it.ro.timeseries = opt.timeseries;
      }
      if (!it.ro.timeseries) it.slot = batched++;
    }
    items.push_back(std::move(it));
  }
  std::vector<const Model*> models(batched);
  for (const Item& it : items)
    if (it.slot != SIZE_MAX) models[it.slot] = &it.p.run->model;
  std::vector<RunResult> results(models.size());
  if (opt.batch && models.size() > 1)
    simulate_batch(models, results, opt.batch_options);
  else
    for (std::size_t i = 0; i < models.size(); ++i) results[i] = simulate(*models[i]);
  outs.clear();
  for (Item& it : items) {
    if (!it.p.run) {
      outs.push_back(outcome_of(sw, it.c, it.p, nullptr));
      continue;
    }
    const RunReport rep = execute(*it.p.run, it.ro, it.slot != SIZE_MAX ? &results[it.slot] : nullptr);
    outs.push_back(outcome_of(sw, it.c, it.p, &rep));
  }
}

}  // namespace

namespace detail {

std::thread worker_thread(std::function<void()> f) {
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  std::thread t;
  try {
    t = std::thread(std::move(f));  // inherits the mask
  } catch (...) {  // no thread (its caller may go on with fewer): this thread's mask as it was
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    throw;
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return t;
}

void run_cases_sampled(const Sweep& sw, const SweepOptions& opt, std::size_t first, const GroupColumns* groups,
                       const std::atomic<bool>* sampling,
                       const std::function<void(CaseOutcome&&, const GroupSample*)>& sink,
                       const std::function<void()>& tick) {
  const std::size_t n_cases = shard_size(sw.case_count, opt.shard);
  const unsigned jobs =
      std::max(1u, std::min<unsigned>(opt.jobs, static_cast<unsigned>(std::max<std::size_t>(n_cases - std::min(first, n_cases), 1))));
  // Outcomes reach the sink in case order through a window of at most `window` cases: a worker does not start
  // a case that far ahead of the oldest unfinished one, so memory does not grow with the sweep. A worker takes
  // up to `chunk` consecutive cases at a time, to step them together.
  const std::size_t window = std::max(limits::kCaseWindowMin, limits::kCaseWindowPerThread * static_cast<std::size_t>(jobs));
  const std::size_t chunk = opt.batch ? std::min(limits::kBatchCases, window / jobs) : 1;
  std::mutex m;
  std::condition_variable cv;
  std::map<std::size_t, std::pair<CaseOutcome, GroupSample>> ready;
  std::size_t next = first, emitted = first, done = first, finished = 0;
  std::exception_ptr error;
  auto worker = [&] {
    struct Finished {  // on every return, after the worker's own locks are released
      std::mutex& m;
      std::condition_variable& cv;
      std::size_t& finished;
      ~Finished() {
        std::lock_guard<std::mutex> lock(m);
        ++finished;
        cv.notify_all();
      }
    } finished_guard{m, cv, finished};
    std::vector<CaseOutcome> outs;
    std::vector<GroupSample> samples;
    std::optional<RowSampler> sampler;
    if (groups) sampler.emplace(*groups);
    CaseMemo memo;
    for (;;) {
      std::size_t n0, n1;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return error || next >= n_cases || next < emitted + window; });
        if (error || next >= n_cases) return;
        n0 = next;
        const std::size_t share = (n_cases - n0) / (limits::kBatchChunksPerWorker * jobs);
        const std::size_t take = opt.batch ? std::clamp(share, limits::kBatchTailCases, chunk) : 1;
        n1 = std::min({n_cases, n0 + take, emitted + window});
        next = n1;
      }
      try {
        run_chunk(sw, opt, n0, n1, outs, memo);
        samples.resize(outs.size());
        if (sampler && (!sampling || sampling->load(std::memory_order_relaxed)))  // here, not in the sink: it holds the lock
          for (std::size_t j = 0; j < outs.size(); ++j) sampler->sample(outs[j].csv_row, samples[j]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        cv.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(m);
      if (error) return;
      for (std::size_t j = 0; j < outs.size(); ++j)
        ready.emplace(n0 + j, std::make_pair(std::move(outs[j]), std::move(samples[j])));
      try {
        for (auto it = ready.begin(); it != ready.end() && it->first == emitted; it = ready.erase(it), ++emitted)
          sink(std::move(it->second.first), groups ? &it->second.second : nullptr);
      } catch (...) {
        error = std::current_exception();
      }
      done += n1 - n0;
      if (opt.progress) opt.progress(done, n_cases);
      cv.notify_all();
    }
  };
  // The signal handler runs on this thread, which only waits and never holds a file half-created.
  std::vector<std::thread> pool;
  pool.reserve(jobs);  // push_back cannot throw with a thread started
  for (unsigned t = 0; t < jobs; ++t) {
    try {
      pool.push_back(worker_thread(worker));
    } catch (const std::system_error&) {  // no more threads: the ones started run every case
      if (pool.empty()) throw;
      break;
    }
  }
  if (tick) {
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, limits::kRowsFlushInterval, [&] { return finished == pool.size(); })) {
      try {
        tick();
      } catch (...) {
        if (!error) error = std::current_exception();
        cv.notify_all();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace detail

void run_cases(const Sweep& sw, const SweepOptions& opt, std::size_t first,
               const std::function<void(CaseOutcome&&)>& sink) {
  run_cases_sampled(sw, opt, first, nullptr, nullptr, [&](CaseOutcome&& o, const GroupSample*) { sink(std::move(o)); });
}

std::vector<CaseOutcome> run_sweep(const Sweep& sw, const SweepOptions& opt) {
  std::vector<CaseOutcome> out;
  run_cases(sw, opt, 0, [&](CaseOutcome&& o) { out.push_back(std::move(o)); });
  return out;
}

}  // namespace ftcsim::io
