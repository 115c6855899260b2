#include <cstdio>

#include "commands.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/output/run.hpp"

namespace ftcsim::cli {

void setup_validate(CLI::App& app, ValidateArgs& o) {
  app.description("Check a scenario without running it: every key, type, range and the wheel layout's rank.");
  app.add_option("scenario", o.scenario, "Scenario YAML file")->required();
  app.add_option("--set", o.sets, kSetHelp)->type_name("KEY=VALUE");
  app.add_flag("--print-resolved", o.print_resolved, "Print the scenario with every default made explicit");
}

Exit run_validate(const ValidateArgs& o) {
  const io::PreparedRun r = io::prepare_file(o.scenario, o.sets);
  print_warnings(r);
  if (o.print_resolved) {
    std::fwrite(r.resolved_yaml.data(), 1, r.resolved_yaml.size(), stdout);
  } else {
    std::printf("ok: %s: %lld steps of %s s, %zu health phase(s), scenario sha256 %s\n", o.scenario.c_str(),
                static_cast<long long>(r.model.steps), format_number(r.model.dt_s).c_str(), r.model.phases.size(),
                r.sha256.c_str());
  }
  return Exit::ok;
}

}  // namespace ftcsim::cli
