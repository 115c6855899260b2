// Sweep preparation and stepping apart: prepares every case of a sweep file as `ftcsim sweep` does (in case
// order, with a sweep worker's memos: SweepCasePreparer) and runs
// each one alone, timing the two separately; then steps the same cases kBatchCases at a time with
// simulate_batch (core/batch.hpp), as the sweep does by default (libm's sin and cos) and with --batch fast.
// Prints one JSON object: the case count, the preparation time per case, and the step rates of exactly these
// cases alone and batched (the "ideal" of docs/performance.md). Last, the least text a case's rows need, whatever
// the code that writes them: its 46 run figures as digits twice (std::to_chars for runs.csv, nlohmann's for
// runs.jsonl) and the SHA-256 of its resolved scenario, timed over the same cases (the first kTextCases).
// Usage: ftcsim_bench_sweep SWEEP.yaml [REPEATS]   (the median of REPEATS passes, default 3)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ftcsim/core/batch.hpp"
#include "ftcsim/core/simulate.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/sha256.hpp"
#include "ftcsim/io/batch/sweep.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ftcsim_bench_sweep SWEEP.yaml [REPEATS]\n");
    return 2;
  }
  using clock = std::chrono::steady_clock;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  try {
    const auto t_load = clock::now();
    const ftcsim::io::Sweep sw = ftcsim::io::load_sweep(argv[1], {});
    const double load_s = std::chrono::duration<double>(clock::now() - t_load).count();
    std::vector<double> prep_s, sim_s, batch_s, fast_s, digits_s, sha_s;
    std::vector<double> figures;  // every case's run figures, kFigures a case
    std::vector<std::string> resolved;
    constexpr std::size_t kFigures = 46;  // 5 x 5 error statistics, 4 x 4 wheel figures, 5 shortfalls
    constexpr std::size_t kTextCases = 16384;  // the cases whose text is timed: about 35 MB held
    double steps = 0, checksum = 0;
    std::size_t invalid = 0;
    for (int r = 0; r < repeats; ++r) {
      double prep = 0, sim = 0;
      steps = 0;
      invalid = 0;
      ftcsim::io::SweepCasePreparer preparer(sw);  // in case order, as a sweep worker prepares its chunks
      for (std::size_t i = 0; i < sw.case_count; ++i) {
        const auto t0 = clock::now();
        std::optional<ftcsim::io::PreparedRun> p;
        try {
          p = preparer.prepare(i);
        } catch (const ftcsim::io::InputError&) {
          ++invalid;
        }
        const auto t1 = clock::now();
        prep += std::chrono::duration<double>(t1 - t0).count();
        if (!p) continue;
        const ftcsim::RunResult res = ftcsim::simulate(p->model);
        sim += std::chrono::duration<double>(clock::now() - t1).count();
        steps += static_cast<double>(p->model.steps);
        checksum += res.metrics.rms(3);  // keeps the run from being optimised away
      }
      prep_s.push_back(prep);
      sim_s.push_back(sim);
      // Batched: the same cases in the sweep's chunks, prepared first (untimed), then stepped.
      for (const ftcsim::BatchSinCos sc : {ftcsim::BatchSinCos::libm, ftcsim::BatchSinCos::polynomial}) {
        double t = 0;
        for (std::size_t i0 = 0; i0 < sw.case_count; i0 += ftcsim::limits::kBatchCases) {
          std::vector<ftcsim::io::PreparedRun> runs;
          for (std::size_t i = i0; i < std::min(sw.case_count, i0 + ftcsim::limits::kBatchCases); ++i) {
            try {
              runs.push_back(ftcsim::io::prepare_sweep_case(sw, i));
            } catch (const ftcsim::io::InputError&) {
            }
          }
          std::vector<const ftcsim::Model*> models;
          for (const auto& run : runs) models.push_back(&run.model);
          std::vector<ftcsim::RunResult> out(models.size());
          const auto t0 = clock::now();
          ftcsim::simulate_batch(models, out, {ftcsim::BatchIsa::automatic, sc});
          t += std::chrono::duration<double>(clock::now() - t0).count();
          for (const auto& o : out) checksum += o.metrics.rms(3);
          if (r == 0 && sc == ftcsim::BatchSinCos::libm)
            for (std::size_t k = 0; k < out.size() && resolved.size() < kTextCases; ++k) {
              const ftcsim::ErrorStats& m = out[k].metrics;
              for (const auto* v : {&m.rms, &m.mean, &m.max_abs, &m.final, &m.steady_state})
                for (int c = 0; c < 5; ++c) figures.push_back((*v)(c));
              const ftcsim::ActuationStats& a = out[k].actuation;
              for (const auto* v : {&a.peak_commanded_rad_s, &a.peak_delivered_rad_s, &a.saturated_time_s, &a.rate_limited_time_s})
                for (int w = 0; w < 4; ++w) figures.push_back((*v)(w));
              figures.insert(figures.end(), {a.shortfall_rms, a.shortfall_max, a.shortfall_rms_components(0),
                                             a.shortfall_rms_components(1), a.shortfall_rms_components(2)});
              resolved.push_back(runs[k].resolved_yaml);
            }
        }
        (sc == ftcsim::BatchSinCos::libm ? batch_s : fast_s).push_back(t);
      }
    }
    for (int r = 0; r < repeats; ++r) {
      char buf[64];
      const auto t0 = clock::now();
      for (const double v : figures) {
        const auto res = std::to_chars(buf, buf + sizeof buf, v);
        checksum += static_cast<double>(res.ptr - buf);
        checksum += static_cast<double>(nlohmann::detail::to_chars(buf, buf + sizeof buf, v) - buf);
      }
      const auto t1 = clock::now();
      for (const auto& y : resolved) checksum += static_cast<double>(ftcsim::io::sha256_hex(y)[0]);
      digits_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      sha_s.push_back(std::chrono::duration<double>(clock::now() - t1).count());
    }
    std::sort(digits_s.begin(), digits_s.end());
    std::sort(sha_s.begin(), sha_s.end());
    const double n_rows = static_cast<double>(std::max<std::size_t>(resolved.size(), 1));
    std::sort(batch_s.begin(), batch_s.end());
    std::sort(fast_s.begin(), fast_s.end());
    const double batch = batch_s[batch_s.size() / 2], fast = fast_s[fast_s.size() / 2];
    std::sort(prep_s.begin(), prep_s.end());
    std::sort(sim_s.begin(), sim_s.end());
    const double prep = prep_s[prep_s.size() / 2], sim = sim_s[sim_s.size() / 2];
    std::printf(
        "{\"cases\": %zu, \"invalid\": %zu, \"load_s\": %.6f, \"prepare_us_per_case\": %.3f, \"steps\": %.0f, "
        "\"simulate_s\": %.6f, \"step_rate_per_s\": %.1f, \"batch_simulate_s\": %.6f, \"batch_step_rate_per_s\": %.1f, "
        "\"fast_simulate_s\": %.6f, \"fast_step_rate_per_s\": %.1f, \"isa\": \"%s\", \"figures_per_case\": %zu, "
        "\"digits_us_per_case\": %.3f, \"sha256_us_per_case\": %.3f, \"checksum\": %.17g}\n",
        sw.case_count, invalid, load_s, prep / static_cast<double>(sw.case_count) * 1e6, steps, sim, steps / sim, batch,
        steps / batch, fast, steps / fast, ftcsim::to_string(ftcsim::resolve_batch_isa(ftcsim::BatchIsa::automatic)),
        kFigures, digits_s[digits_s.size() / 2] / n_rows * 1e6, sha_s[sha_s.size() / 2] / n_rows * 1e6, checksum);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftcsim_bench_sweep: %s\n", e.what());
    return 2;
  }
  return 0;
}
