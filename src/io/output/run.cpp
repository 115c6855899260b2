#include "ftcsim/io/output/run.hpp"

#include "ftcsim/core/constants.hpp"

#include <filesystem>

#include "ftcsim/io/output/atomic_file.hpp"
#include "ftcsim/io/output/output_dir.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/fields.hpp"
#include "ftcsim/io/format/sha256.hpp"

namespace ftcsim::io {

PreparedRun prepare(const Document& doc, const YAML::Node& node, const std::string& pre) {
  return prepare_plan(doc, read_scenario(doc, node, pre), pre);
}

PreparedRun prepare_plan(const Document& doc, Scenario scenario, const std::string& pre) {
  PreparedRun r;
  r.file = doc.source();
  r.scenario = std::move(scenario);
  r.model = plan_scenario(doc, r.scenario, pre);
  r.resolved_yaml = resolved_yaml(r.scenario, r.model);
  if (r.resolved_yaml.size() > limits::kMaxInputFileBytes)  // whatever ftcsim writes, it must read back
    throw InputError(doc.source() + ": the resolved scenario would be " + std::to_string(r.resolved_yaml.size()) +
                     " bytes, and ftcsim reads at most " + std::to_string(limits::kMaxInputFileBytes) +
                     ": give fewer samples");
  r.sha256 = sha256_hex(r.resolved_yaml);
  for (const auto& w : r.model.warnings) {
    const std::string key = join_key(pre, field_key(w.field));
    r.warnings.push_back(doc.where(key) + ": " + key + ": " + warning_message(w));
  }
  return r;
}

PreparedRun prepare_file(const std::string& path, const std::vector<std::string>& sets) {
  Document doc = Document::load_file(path);
  for (const auto& s : sets) doc.apply_set(s);
  return prepare(doc, doc.root());
}

RunReport execute(const PreparedRun& run, const RunOutputs& out, const RunResult* result) {
  namespace fs = std::filesystem;
  RunReport rep;
  rep.scenario_name = run.scenario.name;
  rep.scenario_file = run.file;
  rep.scenario_sha256 = run.sha256;
  rep.scenario = &run.scenario;
  rep.model = &run.model;
  if (out.timeseries && !out.out_dir) throw InputError("--timeseries: needs --out DIR to write timeseries.csv into");
  bool created = false;
  if (out.out_dir) {
    std::error_code ec;
    created = fs::create_directories(*out.out_dir, ec);
    if (!fs::is_directory(*out.out_dir))
      throw OutputError("cannot create the directory " + *out.out_dir +
                        (ec ? ": " + ec.message() : std::string(": a file of that name exists")));
  }
  {
    std::optional<AtomicFile> ts;
    if (out.timeseries) {
      ts.emplace((fs::path(*out.out_dir) / "timeseries.csv").string());
      TimeseriesWriter w(ts->file(), *rep.model, out.timeseries_every);
      rep.result = simulate(run.model, w);
      w.flush();
    } else {
      rep.result = result ? *result : simulate(run.model);
    }
    if (rep.result.status == RunStatus::ok && out.out_dir) {
      const fs::path dir(*out.out_dir);
      // Everything is written to temporaries before the first rename.
      AtomicFile json((dir / "summary.json").string()), csv((dir / "summary.csv").string()),
          yaml((dir / "scenario.resolved.yaml").string());
      json.write(summary_json(rep));
      csv.write(summary_csv(rep));
      yaml.write(run.resolved_yaml);
      if (ts) ts->commit();
      json.commit();
      csv.commit();
      yaml.commit();
      return rep;
    }
  }  // a failed run's temporary time series is gone here
  if (created) {
    std::error_code ec;
    std::filesystem::remove(*out.out_dir, ec);  // only when empty
  }
  return rep;
}

RunReport execute_to_dir(const PreparedRun& run, const std::string& dir, RunOutputs out, bool force,
                         std::vector<std::string>* adopted) {
  OutputDir od("--out", dir, OutputKind::run, force);
  if (adopted) *adopted = od.adopted();
  out.out_dir = od.staging(true).string();
  RunReport rep = execute(run, out);
  // summary.json last: it is what a reader of the directory looks for first.
  if (rep.result.status == RunStatus::ok) od.publish({"scenario.resolved.yaml", "timeseries.csv", "summary.csv", "summary.json"});
  return rep;
}

}  // namespace ftcsim::io
