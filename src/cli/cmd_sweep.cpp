#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/batch/sweep.hpp"

namespace ftcsim::cli {

void setup_sweep(CLI::App& app, SweepArgs& o) {
  app.description(
      "Run every case of a sweep file (a base scenario x a grid of values; docs/sweep-format.md) in parallel and "
      "write one row per case to DIR/runs.csv and DIR/runs.jsonl, then DIR/sweep.json, which marks DIR complete. "
      "Output is byte-identical for any --jobs, and after --resume.");
  app.add_option("sweep", o.sweep, "Sweep YAML file")->required();
  app.add_option("--set", o.sets, "Override a key of the base scenario for every case (KEY=VALUE, repeatable)")
      ->type_name("KEY=VALUE");
  app.add_option("-j,--jobs", o.jobs, "Worker threads, for reading the grid's values and running the cases (default: all cores)")
      ->check(CLI::Range(1u, 4096u));
  app.add_option("--shard", o.shard, "Run only the I-th of N interleaved slices (1 <= I <= N); join with 'ftcsim merge'")
      ->type_name("I/N")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            try {
              io::parse_shard(s);
              return {};
            } catch (const io::InputError& e) {
              const std::string m = e.what();
              return m.rfind("--shard: ", 0) == 0 ? m.substr(9) : m;  // CLI11 names the option itself
            }
          },
          ""));
  auto* dry = app.add_flag("--dry-run", o.dry_run, "List the cases (CSV on stdout) without running them");
  auto* out = app.add_option("--out", o.out_dir,
                              "Directory for runs.csv, runs.jsonl and sweep.json: a new or empty directory, or one "
                              "an earlier sweep or merge wrote (its set is replaced all or nothing; docs/robustness.md)")
                  ->type_name("DIR");
  app.add_flag("--force", o.force, kForceHelp)->needs(out);
  auto* per_run = app.add_flag("--per-run", o.per_run, "Also write each case's summary.json/.csv and scenario into DIR/cases/NNNNNN/");
  app.add_flag("--timeseries", o.timeseries, "With --per-run: also each case's timeseries.csv")->needs(per_run);
  app.add_flag("--resume", o.resume,
               "Continue an interrupted sweep in --out DIR (same sweep, --set and --shard): finished cases are kept")
      ->needs(out)
      ->excludes(dry);
  app.add_option("--batch", o.batch,
                 "How the cases of the fast path, and of the sampled loop under speed, acceleration or lag limits "
                 "with pinv, weighted_pinv or column_removal, with or without encoders and estimated health (Euler, "
                 "no LOS, no pose sensor), that share a trajectory and step are run: exact (default): stepped "
                 "together in SIMD lanes, every row bit for bit as one at a time; fast: the same with a polynomial "
                 "sin and cos (cases with the health per sample keep libm's), about 15-20 % faster, every figure "
                 "within 1e-12 relative (recorded in sweep.json); off: one case at a time (docs/performance.md, "
                 "\"Batched simulation\")")
      ->type_name("MODE")
      ->check(CLI::IsMember({"exact", "fast", "off"}));
  app.add_option("--isa", o.isa,
                 "Instruction set of the batched lanes: auto (default: AVX2 where the CPU has AVX2 and FMA), avx2, or "
                 "portable (the x86-64 baseline); the rows are the same under each")
      ->type_name("ISA")
      ->check(CLI::IsMember({"auto", "avx2", "portable"}));
  app.add_flag("-q,--quiet", o.quiet, "No progress or closing line on stderr");
  app.add_option("--print-case", o.print_case,
                 "Print case N's resolved scenario (what --per-run writes as cases/NNNNNN/scenario.resolved.yaml; its "
                 "SHA-256 is the case's scenario_sha256) and stop; 'ftcsim run' runs it alone")
      ->type_name("N")
      ->excludes(dry)
      ->excludes(out)
      ->excludes(per_run);
}

Exit run_sweep(const SweepArgs& o) {
  const io::Shard shard = io::parse_shard(o.shard);
  if (o.print_case) {
    // Without the planner: only this case's values are read, so memory and time do not grow with the grid.
    const io::Sweep sw = io::read_sweep(o.sweep, o.sets);
    if (*o.print_case >= sw.case_count)
      throw io::InputError("sweep: --print-case " + std::to_string(*o.print_case) + ": " + o.sweep + " has " +
                           std::to_string(sw.case_count) + " case(s), 0 .. " + std::to_string(sw.case_count - 1));
    const io::PreparedRun r = io::prepare_sweep_case(sw, *o.print_case);
    std::fwrite(r.resolved_yaml.data(), 1, r.resolved_yaml.size(), stdout);
    return Exit::ok;
  }
  if (!o.dry_run && o.out_dir.empty())
    throw io::InputError("sweep: --out DIR is required (a non-empty name; or use --dry-run)");
  const unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const io::Sweep sw = io::load_sweep(o.sweep, o.sets, jobs);
  for (const std::string& w : sw.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (o.dry_run) {
    const std::string s = io::dry_run_listing(sw, shard);
    std::fwrite(s.data(), 1, s.size(), stdout);
    return Exit::ok;
  }
  io::SweepOptions opt;
  opt.shard = shard;
  opt.batch = o.batch != "off";
  opt.batch_options.sincos = o.batch == "fast" ? BatchSinCos::polynomial : BatchSinCos::libm;
  for (const auto& [name, isa] : kBatchIsaNames)
    if (o.isa == name) opt.batch_options.isa = isa;
  try {
    resolve_batch_isa(opt.batch_options.isa);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(std::string("sweep: --isa ") + o.isa + ": " + e.what() + "; use --isa auto or portable");
  }
  opt.jobs = jobs;
  if (o.per_run) opt.per_run_dir = o.out_dir;
  opt.timeseries = o.timeseries;
  const bool tty = !o.quiet && ::isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  std::mutex m;
  auto last = t0;
  if (tty)
    opt.progress = [&](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(m);
      const auto now = std::chrono::steady_clock::now();
      if (done != total && now - last < std::chrono::milliseconds(100)) return;
      last = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = el > 0 ? static_cast<double>(done) / el : 0;
      const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0;
      std::fprintf(stderr, "\r%zu/%zu cases  %.0f cases/s  ETA %.1f s   ", done, total, rate, eta);
    };
  const io::SweepTotals t = io::run_sweep_to_dir(sw, opt, o.out_dir, o.resume, o.force);
  print_adopted(o.out_dir, t.adopted);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string csv = (std::filesystem::path(o.out_dir) / "runs.csv").string();
  if (tty) {
    const std::string kept = t.resumed ? fmt::format(" ({} kept from the interrupted run)", t.resumed) : "";
    std::fprintf(stderr, "\r%zu cases%s in %.3f s on %u thread%s; %zu failed; wrote %s\n", t.cases, kept.c_str(), wall,
                 opt.jobs, opt.jobs == 1 ? "" : "s", t.failed, csv.c_str());
  }
  if (t.warned && !o.quiet)
    std::fprintf(stderr, "warning: %zu of %zu cases have warnings; see the warnings column of %s\n", t.warned, t.cases,
                 csv.c_str());
  if (t.failed) {
    std::fprintf(stderr, "error: %zu of %zu cases failed; see the status and error columns of %s\n", t.failed, t.cases,
                 csv.c_str());
    return Exit::cases_failed;
  }
  return Exit::ok;
}

}  // namespace ftcsim::cli
