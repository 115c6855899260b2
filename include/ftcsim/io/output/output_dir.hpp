// An output directory ftcsim owns: its marker (DIR/.ftcsim), its lock, and a publish that is all or nothing.
// Rules, the marker's format and the recovery after a crash: docs/robustness.md "Output directories".
#pragma once
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ftcsim::io {

// What an output directory holds; each kind has its own file names.
enum class OutputKind { run, sweep };
const char* to_string(OutputKind k);
// Every name ftcsim writes at the top of a directory of that kind: the only names a marker may list and the
// only ones --force replaces.
const std::vector<std::string>& own_names(OutputKind k);

inline constexpr const char* kMarkerFile = ".ftcsim";
inline constexpr const char* kOldSetDir = ".ftcsim-old";  // the previous set while a publish switches

class OutputDir {
 public:
  // `option` names the directory in messages ("--out"). Creates DIR when absent and takes its lock (one
  // writer per directory). A DIR that is not empty must hold ftcsim's marker of this kind; with `force`, an
  // unmarked DIR is adopted and only its entries of own_names(kind) are ever replaced. An interrupted publish
  // is undone: the previous set is put back. Throws InputError (exit 2) or OutputError.
  // `inputs`: entries of DIR that are this command's own inputs (the shards a merge reads): they do not make
  // DIR foreign, and are never touched.
  OutputDir(const std::string& option, const std::filesystem::path& dir, OutputKind kind, bool force,
            const std::vector<std::string>& inputs = {});
  // Unless publish() succeeded: removes the staging directory (unless keep_staging()), the marker ftcsim
  // wrote at the claim, and DIR itself when ftcsim created it and it is empty again.
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // DIR/.KIND-partial, where the new set is written; `fresh` empties it first.
  std::filesystem::path staging(bool fresh);
  // The staging directory survives a failure (a sweep's rows wait there for --resume).
  void keep_staging();
  // The entries an adopted (--force) directory held under ftcsim's names: publish() replaces them.
  const std::vector<std::string>& adopted() const { return adopted_; }
  // Replaces the set the marker lists with the entries `names` of the staging directory, moved in this order
  // (the last one marks the directory complete); names absent from staging are skipped. All or nothing: on
  // any failure the previous set is put back and OutputError is thrown. Returns the replaced entries' names.
  std::vector<std::string> publish(const std::vector<std::string>& names);

 private:
  void claim(const std::string& name, const std::vector<std::string>& inputs, bool force);
  std::filesystem::path dir_, top_created_;  // top_created_: the highest directory the claim created
  std::string option_;
  OutputKind kind_;
  int lock_fd_{-1};
  bool created_dir_{false}, marker_at_claim_{false}, published_{false}, keep_staging_{false};
  std::vector<std::string> files_;  // the set the marker lists
  std::vector<std::string> adopted_;
  std::unique_ptr<class SignalCleanup> on_signal_;  // what the destructor removes, for SIGINT and SIGTERM
};

namespace detail {
// Called before each rename of a publish with its running number; a test makes it throw to check the
// rollback. Null in the tool.
extern void (*publish_step_hook)(std::size_t step);
}  // namespace detail

}  // namespace ftcsim::io
