// Output directories ftcsim owns: the marker, the lock, the claim and the publish (docs/robustness.md).
#include "ftcsim/io/output/output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/output/atomic_file.hpp"

namespace ftcsim::io {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace detail {
void (*publish_step_hook)(std::size_t) = nullptr;
}

const char* to_string(OutputKind k) { return k == OutputKind::run ? "run" : "sweep"; }

const std::vector<std::string>& own_names(OutputKind k) {
  static const std::vector<std::string> run{"summary.json", "summary.csv", "scenario.resolved.yaml", "timeseries.csv"};
  // runs.json: the format before runs.jsonl.
  static const std::vector<std::string> sweep{"runs.csv", "runs.jsonl", "groups.csv", "cases", "sweep.json", "runs.json"};
  return k == OutputKind::run ? run : sweep;
}

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// Present as anything, a dangling symlink included.
bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

// A temporary of an atomic write (AtomicFile): .NAME.tmp.XXXXXX, NAME among `names`.
bool is_temporary_of(const std::string& file, const std::vector<std::string>& names) {
  const std::string tag = ".tmp.";
  if (file.size() < 2 + tag.size() + 6 || file[0] != '.') return false;
  const std::string stem = file.substr(1, file.size() - 1 - tag.size() - 6);
  return file.compare(file.size() - tag.size() - 6, tag.size(), tag) == 0 && contains(names, stem);
}

// The first entry at or below `p` (one of ftcsim's names) that ftcsim would not have written, or "".
std::string foreign_entry(const fs::path& p, const std::string& name) {
  std::error_code ec;
  const fs::file_type t = fs::symlink_status(p, ec).type();
  if (name != "cases") return t == fs::file_type::regular ? "" : p.string();
  if (t != fs::file_type::directory) return p.string();
  const std::vector<std::string>& run_files = own_names(OutputKind::run);
  for (const auto& c : fs::directory_iterator(p, ec)) {
    const std::string n = c.path().filename().string();
    if (c.symlink_status().type() != fs::file_type::directory || n.empty() ||
        !std::all_of(n.begin(), n.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      return c.path().string();
    std::error_code ec2;
    for (const auto& f : fs::directory_iterator(c.path(), ec2)) {
      const std::string fn = f.path().filename().string();
      if (f.symlink_status().type() != fs::file_type::regular ||
          !(contains(run_files, fn) || is_temporary_of(fn, run_files)))
        return f.path().string();
    }
    if (ec2) return c.path().string();
  }
  return ec ? p.string() : "";
}

std::string names_text(const std::vector<std::string>& v, std::size_t most = 6) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < most; ++i) s += (i ? ", " : "") + v[i];
  if (v.size() > most) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

std::string staging_name(OutputKind k) { return std::string(".") + to_string(k) + "-partial"; }

struct Marker {
  std::string kind;
  std::vector<std::string> files;
  bool publishing{false};
  std::vector<std::string> old_files, new_files;
};

void write_marker(const fs::path& dir, OutputKind kind, const std::vector<std::string>& files,
                  const std::vector<std::string>* publishing_new = nullptr) {
  ordered_json j;
  j["ftcsim_output"] = to_string(kind);
  j["files"] = files;
  if (publishing_new) j["publishing"] = {{"old", files}, {"new", *publishing_new}};
  AtomicFile f((dir / kMarkerFile).string());
  f.write(j.dump(1) + "\n");
  f.commit();
}

Marker read_marker(const fs::path& path, OutputKind kind, const std::string& option) {
  const std::string where = path.string();
  const auto bad = [&](const std::string& why) {
    return InputError(where + ": not ftcsim's marker of an output directory (" + why +
                      "); ftcsim writes only into directories it marked itself: choose another " + option);
  };
  std::error_code ec;
  if (fs::symlink_status(path, ec).type() != fs::file_type::regular) throw bad("not a regular file");
  if (fs::file_size(path, ec) > limits::kMaxMarkerBytes)
    throw bad("larger than " + std::to_string(limits::kMaxMarkerBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  ordered_json j;
  try {
    j = ordered_json::parse(ss.str());
  } catch (const std::exception&) {
    throw bad("not valid JSON");
  }
  Marker m;
  const auto names = [&](const ordered_json& a, const char* key) {
    if (!a.is_array()) throw bad(std::string(key) + " is not a list");
    std::vector<std::string> out;
    for (const auto& e : a) {
      if (!e.is_string() || !contains(own_names(kind), e.get<std::string>()))
        throw bad(std::string(key) + " lists " + e.dump() + ", not a name ftcsim writes in a " + to_string(kind) +
                  " directory");
      out.push_back(e.get<std::string>());
    }
    return out;
  };
  if (!j.is_object() || !j.contains("ftcsim_output") || !j["ftcsim_output"].is_string() || !j.contains("files"))
    throw bad("expected the keys ftcsim_output and files");
  m.kind = j["ftcsim_output"].get<std::string>();
  if (m.kind != to_string(kind)) return m;  // the caller names the other kind
  m.files = names(j["files"], "files");
  if (j.contains("publishing")) {
    const ordered_json& p = j["publishing"];
    if (!p.is_object() || !p.contains("old") || !p.contains("new")) throw bad("publishing needs old and new");
    m.publishing = true;
    m.old_files = names(p["old"], "publishing.old");
    m.new_files = names(p["new"], "publishing.new");
  }
  return m;
}

void move(const fs::path& from, const fs::path& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw OutputError("cannot move " + from.string() + " to " + to.string() + ": " + errno_text());
}

// Puts the previous set back after a publish stopped part-way: the new entries already moved into DIR go back
// to staging (a new entry has left staging), then the old ones return from .ftcsim-old.
void undo_publish(const fs::path& dir, const fs::path& staging, const std::vector<std::string>& old_files,
                  const std::vector<std::string>& new_files) {
  const fs::path old = dir / kOldSetDir;
  std::error_code ec;
  fs::create_directory(staging, ec);
  for (auto it = new_files.rbegin(); it != new_files.rend(); ++it)
    if (!present(staging / *it) && present(dir / *it)) move(dir / *it, staging / *it);
  for (const auto& x : old_files)
    if (present(old / x) && !present(dir / x)) move(old / x, dir / x);
  fs::remove(old, ec);  // only when empty
}

// The directories a claim created, from DIR up to `top`, each only when it is empty again.
void remove_created(const fs::path& dir, const fs::path& top) {
  std::error_code ec;
  for (fs::path p = dir;; p = p.parent_path())
    if (!fs::remove(p, ec) || p == top || !p.has_parent_path() || p.parent_path() == p) break;
}

void check_path(const std::string& option, const fs::path& dir) {
  const std::string s = dir.string();
  if (s.empty()) throw InputError(option + ": the directory name is empty; expected a directory to write into");
  if (s.size() > limits::kMaxOutputPathChars)
    throw InputError(option + ": the directory name is " + std::to_string(s.size()) + " characters long; expected at most " +
                     std::to_string(limits::kMaxOutputPathChars) + " (so that every file below it fits the system's limit)");
  for (const auto& part : dir)
    if (part.string().size() > limits::kMaxPathComponentChars)
      throw InputError(option + ": a part of the directory name is " + std::to_string(part.string().size()) +
                       " characters long; expected at most " + std::to_string(limits::kMaxPathComponentChars));
}

}  // namespace

OutputDir::OutputDir(const std::string& option, const fs::path& dir, OutputKind kind, bool force,
                     const std::vector<std::string>& inputs)
    : dir_(dir), option_(option), kind_(kind) {
  check_path(option, dir);
  const std::string name = option + " " + dir.string();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) {
    // The highest missing ancestor is what a failed run removes again.
    fs::path top = dir;
    while (top.has_parent_path() && top.parent_path() != top && !present(top.parent_path())) top = top.parent_path();
    if (!fs::create_directories(dir, ec) && ec)
      throw OutputError(name + ": cannot create the directory: " + ec.message());
    created_dir_ = true;
    top_created_ = top;
  } else if (st.type() != fs::file_type::directory) {
    throw InputError(name + ": " + (ec ? ec.message() : "a file of that name exists") + "; expected a directory");
  }
  lock_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0) throw OutputError(name + ": cannot open the directory: " + errno_text());
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw InputError(name + ": another ftcsim run, sweep or merge is writing into this directory (its lock is "
                     "held); wait for it or choose another " + option);
  }
  try {
    claim(name, inputs, force);
  } catch (...) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (created_dir_) remove_created(dir, top_created_);
    throw;
  }
}

// Holds the lock. A marker's temporaries are ftcsim's whatever the directory.
void OutputDir::claim(const std::string& name, const std::vector<std::string>& inputs, bool force) {
  const fs::path& dir = dir_;
  const OutputKind kind = kind_;
  const std::string& option = option_;
  std::error_code ec;
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (is_temporary_of(n, {kMarkerFile}) && e.symlink_status().type() == fs::file_type::regular) {
      std::error_code ec2;
      fs::remove(e.path(), ec2);
    } else if (!contains(inputs, n) || contains(own_names(kind), n)) {
      entries.push_back(n);
    }
  }
  if (ec) throw OutputError(name + ": cannot list the directory: " + ec.message());
  std::sort(entries.begin(), entries.end());
  const fs::path marker = dir / kMarkerFile;
  const std::string staging = staging_name(kind);
  if (present(marker)) {
    Marker m = read_marker(marker, kind, option);
    if (m.kind != to_string(kind))
      throw InputError(name + " holds ftcsim's " + m.kind + " output (" + marker.string() + "); a " + to_string(kind) +
                       " writes only into an empty directory or one holding a " + to_string(kind) +
                       "'s output: choose another " + option);
    if (m.publishing) {  // a publish that stopped part-way: the previous set comes back
      undo_publish(dir, dir / staging, m.old_files, m.new_files);
      write_marker(dir, kind, m.old_files);
      m.files = m.old_files;
    }
    files_ = m.files;
    fs::remove_all(dir / kOldSetDir, ec);  // a publish that ended after its last switch
  } else if (entries.empty()) {
    marker_at_claim_ = true;
  } else if (!force) {
    throw InputError(name + " is not empty (it holds " + names_text(entries) + ") and has no ftcsim marker (" + marker.string() +
                     "): ftcsim writes only into a new or empty directory, or one it wrote itself, so that it never "
                     "replaces a file of yours. Choose another " + option + ", or add --force to replace only the "
                     "names a " + to_string(kind) + " writes (" + names_text(own_names(kind), 99) + ") and keep the rest");
  }
  // A name ftcsim writes that the marker does not list is the user's: a new result would replace it.
  for (const auto& n : own_names(kind))
    if (!contains(files_, n) && present(dir / n)) {
      if (!force)
        throw InputError((dir / n).string() + ": not written by ftcsim (" + marker.string() +
                         " does not list it), and a " + to_string(kind) + " writes that name: move it out of " +
                         dir.string() + ", choose another " + option + ", or add --force to replace it");
      adopted_.push_back(n);
      files_.push_back(n);
    }
  for (const auto& f : files_)
    if (present(dir / f)) {
      const std::string foreign = foreign_entry(dir / f, f);
      if (!foreign.empty())
        throw InputError(foreign + ": not a file ftcsim wrote, yet " + (dir / f).string() +
                         " is ftcsim's and a new result replaces it: move it out of " + dir.string() +
                         ", or choose another " + option);
    }
  // Marked only once nothing refuses it.
  if (marker_at_claim_ || !adopted_.empty() || !present(marker)) write_marker(dir, kind, files_);
  std::vector<std::pair<std::string, bool>> cleanup{{(dir / staging).string(), true}};
  if (marker_at_claim_) cleanup.emplace_back(marker.string(), false);
  if (created_dir_)
    for (fs::path p = dir;; p = p.parent_path()) {
      cleanup.emplace_back(p.string(), true);
      if (p == top_created_ || !p.has_parent_path() || p.parent_path() == p) break;
    }
  on_signal_ = std::make_unique<SignalCleanup>(cleanup);
}

void OutputDir::keep_staging() {
  keep_staging_ = true;
  on_signal_->release();
}

OutputDir::~OutputDir() {
  if (lock_fd_ < 0) return;
  on_signal_.reset();
  std::error_code ec;
  if (!published_ && !keep_staging_) {
    fs::remove_all(dir_ / staging_name(kind_), ec);
    if (marker_at_claim_) fs::remove(dir_ / kMarkerFile, ec);
    if (created_dir_ && marker_at_claim_) remove_created(dir_, top_created_);
  }
  ::close(lock_fd_);
}

fs::path OutputDir::staging(bool fresh) {
  const fs::path s = dir_ / staging_name(kind_);
  std::error_code ec;
  if (fresh) fs::remove_all(s, ec);
  fs::create_directory(s, ec);
  if (!fs::is_directory(s)) throw OutputError("cannot create " + s.string() + (ec ? ": " + ec.message() : std::string()));
  return s;
}

std::vector<std::string> OutputDir::publish(const std::vector<std::string>& names) {
  const fs::path staging = dir_ / staging_name(kind_), old = dir_ / kOldSetDir;
  std::vector<std::string> incoming;
  for (const auto& n : names)
    if (present(staging / n)) incoming.push_back(n);
  const std::vector<std::string> outgoing = files_;
  std::error_code ec;
  fs::remove_all(old, ec);
  write_marker(dir_, kind_, outgoing, &incoming);
  std::size_t step = 0;
  try {
    if (!fs::create_directory(old, ec) && ec) throw OutputError("cannot create " + old.string() + ": " + ec.message());
    for (const auto& x : outgoing)
      if (present(dir_ / x)) {
        if (detail::publish_step_hook) detail::publish_step_hook(step);
        ++step;
        move(dir_ / x, old / x);
      }
    for (const auto& x : incoming) {
      if (detail::publish_step_hook) detail::publish_step_hook(step);
      ++step;
      if (present(dir_ / x)) throw OutputError((dir_ / x).string() + " appeared during the publish; it is kept");
      move(staging / x, dir_ / x);
    }
  } catch (const std::exception& e) {
    std::string why = e.what();
    try {
      undo_publish(dir_, staging, outgoing, incoming);
      write_marker(dir_, kind_, outgoing);
    } catch (const std::exception& e2) {
      throw OutputError(option_ + " " + dir_.string() + ": publishing the new result failed (" + why +
                        ") and so did putting the previous one back (" + e2.what() +
                        "); the next ftcsim run, sweep or merge into it finishes putting it back");
    }
    throw OutputError(option_ + " " + dir_.string() + ": could not publish the new result (" + why +
                      "); the previous result is unchanged");
  }
  write_marker(dir_, kind_, incoming);  // the switch: from here the new set is the directory's
  files_ = incoming;
  published_ = true;
  on_signal_->release();
  fs::remove_all(old, ec);
  fs::remove_all(staging, ec);
  return outgoing;
}

}  // namespace ftcsim::io
