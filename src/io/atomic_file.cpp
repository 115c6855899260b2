#include "ftcsim/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>

#include "ftcsim/io/error.hpp"

namespace ftcsim::io {

namespace {

// Fixed, async-signal-safe registry of live temporaries.
constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];

int register_tmp(const std::string& p) {
  if (p.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(g_paths[i], p.c_str(), p.size() + 1);
      return i;
    }
  }
  return -1;
}
void unregister_tmp(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

extern "C" void on_signal(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load()) ::unlink(g_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

AtomicFile::AtomicFile(std::string final_path) : final_(std::move(final_path)) {
  namespace fs = std::filesystem;
  const fs::path target(final_);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  std::unique_ptr<char[]> buf(new char[tmpl.size() + 1]);
  std::memcpy(buf.get(), tmpl.c_str(), tmpl.size() + 1);
  const int fd = ::mkstemp(buf.get());
  if (fd < 0) throw OutputError("cannot create a file in " + dir.string() + ": " + errno_text());
  tmp_ = buf.get();
  slot_ = register_tmp(tmp_);
  ::fchmod(fd, 0644);
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    unregister_tmp(slot_);
    throw OutputError("cannot open " + tmp_ + ": " + errno_text());
  }
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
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
    slot_ = -1;
    throw OutputError("cannot write " + final_ + ": " + errno_text());
  }
  if (std::rename(tmp_.c_str(), final_.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp_.c_str());
    unregister_tmp(slot_);
    slot_ = -1;
    throw OutputError("cannot rename onto " + final_ + ": " + why);
  }
  unregister_tmp(slot_);
  slot_ = -1;
}

void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::unique_ptr<AtomicFile>> pending;
  for (const auto& [path, content] : files) {
    pending.push_back(std::make_unique<AtomicFile>(path));
    pending.back()->write(content);
  }
  for (auto& f : pending) f->commit();
}

void install_signal_cleanup() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

}  // namespace ftcsim::io
