#include <cstdio>

#include "commands.hpp"
#include "ftcsim/io/batch/sweep.hpp"

namespace ftcsim::cli {

void setup_merge(CLI::App& app, MergeArgs& o) {
  app.description(
      "Join the output directories of 'ftcsim sweep --shard I/N' runs into exactly the runs.csv, runs.jsonl and "
      "sweep.json that one unsharded run writes. Every input is checked first; any doubt is exit 2 with the reason.");
  app.add_option("dirs", o.dirs, "Shard output directories (all N of them)")->required();
  app.add_option("--out", o.out_dir, "Directory for the merged files (not an input, nor inside one)")->required()->type_name("DIR");
  app.add_flag("--force", o.force, kForceHelp);
}

Exit run_merge(const MergeArgs& o) {
  const io::SweepTotals t = io::merge_shards(o.dirs, o.out_dir, o.force);
  print_adopted(o.out_dir, t.adopted);
  if (t.warned)
    std::fprintf(stderr, "warning: %zu of %zu cases have warnings; see the warnings column of %s/runs.csv\n", t.warned,
                 t.cases, o.out_dir.c_str());
  if (t.failed) {
    std::fprintf(stderr, "error: %zu of %zu cases failed; see the status and error columns of %s/runs.csv\n", t.failed,
                 t.cases, o.out_dir.c_str());
    return Exit::cases_failed;
  }
  return Exit::ok;
}

}  // namespace ftcsim::cli
