// ftcsim: wires the subcommands; every error ends here as one line on stderr and a distinct exit code.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/version.hpp"

int main(int argc, char** argv) {
  using ftcsim::cli::Exit;
  CLI::App app{
      "ftcsim: fault-tolerant kinematic control of four-mecanum-wheel omnidirectional robots.\n"
      "Simulates a YAML scenario (geometry, roller layout, actuator faults, controller, trajectory) and reports\n"
      "RMS and mean tracking errors. Docs: docs/scenario-format.md, docs/model.md.\n"
      "Exit codes: 0 ok, 1 output or internal failure, 2 invalid input, 3 non-finite run, 4 some sweep cases failed.",
      "ftcsim"};
  app.set_version_flag("--version", std::string("ftcsim ") + ftcsim::version() + " (" + ftcsim::git_commit() + ")");
  app.require_subcommand(1);

  ftcsim::cli::RunArgs run_opts;
  ftcsim::cli::ValidateArgs validate_opts;
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario and print its error table");
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file without running it");
  ftcsim::cli::SweepArgs sweep_opts;
  ftcsim::cli::MergeArgs merge_opts;
  CLI::App* sweep = app.add_subcommand("sweep", "Run every case of a sweep grid in parallel, optionally one shard");
  CLI::App* merge = app.add_subcommand("merge", "Join sharded sweep outputs into the files of one unsharded sweep");
  ftcsim::cli::setup_run(*run, run_opts);
  ftcsim::cli::setup_validate(*validate, validate_opts);
  ftcsim::cli::setup_sweep(*sweep, sweep_opts);
  ftcsim::cli::setup_merge(*merge, merge_opts);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "error: %s (see ftcsim --help)\n", e.what());
    return static_cast<int>(Exit::invalid);
  }

  ftcsim::io::install_signal_cleanup();
  try {
    Exit code = Exit::ok;
    if (*run) code = ftcsim::cli::run_run(run_opts);
    if (*validate) code = ftcsim::cli::run_validate(validate_opts);
    if (*sweep) code = ftcsim::cli::run_sweep(sweep_opts);
    if (*merge) code = ftcsim::cli::run_merge(merge_opts);
    return static_cast<int>(code);
  } catch (const ftcsim::io::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return static_cast<int>(Exit::invalid);
  } catch (const ftcsim::io::OutputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return static_cast<int>(Exit::failure);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return static_cast<int>(Exit::failure);
  }
}
