#include "ftcsim/io/output/atomic_file.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <ctime>
#include <cstring>
#include <filesystem>
#include <memory>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/io/format/error.hpp"

namespace ftcsim::io {

// Registry of live temporaries, read by the signal handler: a list of nodes that only grows to the most
// temporaries ever alive at once and is never freed. A node is claimed (`owned`), its path written, and only
// then marked `live`, so the handler never sees a half-written path. Async-signal-safe: atomics and unlink.
struct TmpNode {
  std::atomic<bool> owned{false}, live{false};
  char path[4096];
  TmpNode* next{nullptr};
};
namespace {

std::atomic<TmpNode*> g_head{nullptr};
std::atomic<bool> g_stopping{false};  // a signal arrived: no new temporaries
std::atomic<int> g_creating{0};       // threads between their g_stopping check and their registration
// How long the handler waits for the threads in that window to register [5 ms steps]. They only have mkstemp and
// a list insertion left, but 200 threads on two cores under a sanitizer took over a second.
constexpr int kSignalWaitSteps = 2000;

// Blocks SIGINT and SIGTERM on this thread for its lifetime, so that the handler never runs on a thread inside
// the window (it would wait for itself, and miss the file it is creating); a signal that arrives meanwhile is
// handled by another thread, or on this one once the window is closed.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &old_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t old_;
};

TmpNode* register_tmp(const std::string& p) {
  if (p.size() >= sizeof(TmpNode::path)) return nullptr;
  TmpNode* n = nullptr;
  for (TmpNode* it = g_head.load(); it && !n; it = it->next) {
    bool expected = false;
    if (it->owned.compare_exchange_strong(expected, true)) n = it;
  }
  if (!n) {
    n = new TmpNode;
    n->owned.store(true);
    n->next = g_head.load();
    while (!g_head.compare_exchange_weak(n->next, n)) {
    }
  }
  std::memcpy(n->path, p.c_str(), p.size() + 1);
  n->live.store(true);  // after the path
  return n;
}
void unregister_tmp(TmpNode* n) {
  if (!n) return;
  n->live.store(false);
  n->owned.store(false);
}

// Paths the handler removes after the temporaries, in slot order: what a claim of an output directory made
// and a failed run would remove again (output_dir.cpp). rmdir and unlink only succeed on what is empty or ours.
struct CleanupSlot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 live
  bool is_dir{false};
  char path[4096];
};
constexpr std::size_t kCleanupSlots = 16;
CleanupSlot g_cleanup[kCleanupSlots];

extern "C" void on_signal(int sig) {
  g_stopping.store(true);
  // Threads already creating a temporary register it first (at most 10 s): then every file is in the list.
  for (int i = 0; i < kSignalWaitSteps && g_creating.load() != 0; ++i) {
    const timespec wait{0, 5'000'000};
    ::nanosleep(&wait, nullptr);
  }
  for (TmpNode* it = g_head.load(); it; it = it->next)
    if (it->live.load()) ::unlink(it->path);
  for (auto& c : g_cleanup)
    if (c.state.load() == 2) c.is_dir ? ::rmdir(c.path) : ::unlink(c.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

std::string errno_text() { return std::strerror(errno); }

AtomicFile::AtomicFile(std::string final_path) : final_(std::move(final_path)) {
  namespace fs = std::filesystem;
  const fs::path target(final_);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::unique_ptr<char[]> buf(new char[tmpl.size() + 1]);
  std::memcpy(buf.get(), tmpl.c_str(), tmpl.size() + 1);
  const SignalsBlocked blocked;  // until the temporary is registered
  g_creating.fetch_add(1);
  if (g_stopping.load()) {
    g_creating.fetch_sub(1);
    throw OutputError("interrupted: no new file in " + dir.string());
  }
  const int fd = ::mkstemp(buf.get());
  if (fd < 0) {
    g_creating.fetch_sub(1);
    throw OutputError("cannot create a file in " + dir.string() + ": " + errno_text());
  }
  tmp_ = buf.get();
  slot_ = register_tmp(tmp_);
  g_creating.fetch_sub(1);
  ::fchmod(fd, 0644);
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    unregister_tmp(slot_);
    throw OutputError("cannot open " + tmp_ + ": " + errno_text());
  }
  // Fully buffered in stdio's own block: glibc takes no size without a buffer, and a 1 MiB one per file would
  // cost a sweep with --jobs 200 --per-run 200 MiB. Large outputs (the time series) hand over whole blocks.
  std::setvbuf(f_, nullptr, _IOFBF, 0);
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    ::unlink(tmp_.c_str());
  }
  unregister_tmp(slot_);
}

void AtomicFile::write(std::string_view s) {
  if (std::fwrite(s.data(), 1, s.size(), f_) != s.size()) throw OutputError("cannot write " + final_ + ": " + errno_text());
}

void AtomicFile::commit() {
  const bool ok = std::fflush(f_) == 0 && !std::ferror(f_);
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (!ok || rc != 0) {
    ::unlink(tmp_.c_str());
    unregister_tmp(slot_);
    slot_ = nullptr;
    throw OutputError("cannot write " + final_ + ": " + errno_text());
  }
  if (std::rename(tmp_.c_str(), final_.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp_.c_str());
    unregister_tmp(slot_);
    slot_ = nullptr;
    throw OutputError("cannot rename onto " + final_ + ": " + why);
  }
  unregister_tmp(slot_);
  slot_ = nullptr;
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<AtomicFile>> pending;
  for (const auto& [path, content] : files) {
    pending.push_back(std::make_unique<AtomicFile>(path));
    pending.back()->write(content);
  }
  for (auto& f : pending) f->commit();
}

SignalCleanup::SignalCleanup(const std::vector<std::pair<std::string, bool>>& paths) {
  std::size_t next = 0;
  for (const auto& [path, is_dir] : paths) {
    if (path.size() >= sizeof(CleanupSlot::path)) continue;
    for (; next < kCleanupSlots; ++next) {
      int expected = 0;
      if (g_cleanup[next].state.compare_exchange_strong(expected, 1)) break;
    }
    if (next == kCleanupSlots) return;  // best effort: the claim's own destructor still cleans up
    CleanupSlot& c = g_cleanup[next];
    c.is_dir = is_dir;
    std::memcpy(c.path, path.c_str(), path.size() + 1);
    c.state.store(2);
    slots_.push_back(next++);
  }
}

void SignalCleanup::release() {
  for (const std::size_t i : slots_) g_cleanup[i].state.store(0);
  slots_.clear();
}

void install_signal_cleanup() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

}  // namespace ftcsim::io
