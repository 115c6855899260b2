// Outputs are written to a temporary file in the target directory and renamed into place, so a failed
// or interrupted run leaves no partial file and keeps earlier results.
#pragma once
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ftcsim::io {

struct TmpNode;

class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);  // throws OutputError
  ~AtomicFile();                                // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* file() { return f_; }
  void write(std::string_view s);
  void commit();  // flush, close, rename onto the final path; throws OutputError
  const std::string& path() const { return final_; }

 private:
  std::string final_, tmp_;
  std::FILE* f_{nullptr};
  TmpNode* slot_{nullptr};  // its entry in the signal handler's registry
};

// Writes every (path, content) pair to temporaries first, then renames them all.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

// Paths that SIGINT/SIGTERM remove after the temporaries, in this order, until release() or destruction:
// (path, is_dir) pairs, a directory removed only when empty. At most 16 at a time (best effort beyond).
class SignalCleanup {
 public:
  SignalCleanup() = default;
  explicit SignalCleanup(const std::vector<std::pair<std::string, bool>>& paths);
  ~SignalCleanup() { release(); }
  SignalCleanup(const SignalCleanup&) = delete;
  SignalCleanup& operator=(const SignalCleanup&) = delete;
  void release();

 private:
  std::vector<std::size_t> slots_;
};

// SIGINT/SIGTERM remove every live temporary and SignalCleanup path, then end the process as the signal would.
void install_signal_cleanup();

// strerror(errno), for the messages of failed system calls.
std::string errno_text();

}  // namespace ftcsim::io
