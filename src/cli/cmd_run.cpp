#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "ftcsim/core/error.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/run.hpp"

namespace ftcsim::cli {


void setup_run(CLI::App& app, RunArgs& o) {
  app.description(
      "Simulate one scenario: closed-loop kinematics of a four-mecanum robot with actuator faults. Prints the RMS, "
      "mean, max, final and steady-state tracking errors.");
  app.add_option("scenario", o.scenario, "Scenario YAML file (docs/scenario-format.md); - reads standard input")->required();
  app.add_option("--set", o.sets, kSetHelp)->type_name("KEY=VALUE");
  app.add_option("--out", o.out_dir,
                 "Write summary.json, summary.csv and scenario.resolved.yaml into DIR: a new or empty directory, or "
                 "one an earlier 'ftcsim run' wrote (its files are replaced together; docs/robustness.md)")
      ->type_name("DIR")
      ->each([&o](const std::string&) { o.out_given = true; });
  app.add_flag("--force", o.force, kForceHelp);
  auto* ts = app.add_flag("--timeseries", o.timeseries, "Also stream timeseries.csv (every sample) into --out DIR");
  app.add_option("--every", o.every,
                 "With --timeseries: write every Nth sample (t = 0, N dt, 2 N dt, ...) and the last one; the "
                 "metrics still use every sample")
      ->type_name("N")
      ->check(CLI::Range(std::int64_t{1}, std::numeric_limits<std::int64_t>::max()))
      ->needs(ts);
  app.add_flag("--json", o.json, "Print the summary JSON on stdout instead of the table");
  app.add_flag("-q,--quiet", o.quiet, "Print nothing on stdout");
}

Exit run_run(const RunArgs& o) {
  if (o.timeseries && !o.out_given) {
    std::fprintf(stderr, "error: --timeseries needs --out DIR to write timeseries.csv into\n");
    return Exit::invalid;
  }
  const io::PreparedRun prepared = io::prepare_file(o.scenario, o.sets);
  print_warnings(prepared);
  io::RunOutputs outs;
  outs.timeseries = o.timeseries;
  outs.timeseries_every = o.every;
  std::vector<std::string> adopted;
  const io::RunReport rep =
      o.out_given ? io::execute_to_dir(prepared, o.out_dir, outs, o.force, &adopted) : io::execute(prepared, outs);
  if (rep.result.status != RunStatus::ok) {
    std::fprintf(stderr, "error: %s: %s; nothing was written\n", o.scenario.c_str(),
                 io::diverged_message(rep.result).c_str());
    return Exit::diverged;
  }
  print_adopted(o.out_dir, adopted);
  if (!o.quiet) {
    const std::string text = o.json ? io::summary_json(rep) : io::summary_table(rep);
    std::fwrite(text.data(), 1, text.size(), stdout);
  }
  return Exit::ok;
}

}  // namespace ftcsim::cli
