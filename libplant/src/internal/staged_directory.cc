#include "internal/staged_directory.h"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <system_error>

#include "propsense/train/error.h"

namespace propsense::plant::internal {
namespace {

namespace fs = std::filesystem;

// What the signal handler removes: fixed storage (the handler may not allocate or lock), a state
// per slot (0 free, 1 being filled, 2 registered), removed in reverse order of registration so
// a folder's entries go before the folder. More entries than slots are still written, only not
// removed on a signal (a leftover staging folder, never a changed target).
constexpr std::size_t kMaxStagedEntries = 512;
constexpr std::size_t kMaxStagedPath = 4096;
struct StagedSlot {
  std::atomic<int> state{0};
  std::array<char, kMaxStagedPath> path{};
};
std::array<StagedSlot, kMaxStagedEntries>& StagedTable() {
  static std::array<StagedSlot, kMaxStagedEntries> table;
  return table;
}
std::atomic<std::size_t>& StagedCount() {
  static std::atomic<std::size_t> count{0};
  return count;
}

struct PreviousHandlers {
  struct sigaction interrupt {};
  struct sigaction terminate {};
};
PreviousHandlers& Previous() {
  static PreviousHandlers previous;
  return previous;
}
std::mutex& InstallMutex() {
  static std::mutex mutex;
  return mutex;
}
int& ActiveStagings() {
  static int active = 0;
  return active;
}

extern "C" void RemoveStagedAndChain(int signal_number) {
  auto& table = StagedTable();
  const std::size_t count = std::min(StagedCount().load(), kMaxStagedEntries);
  for (std::size_t k = count; k-- > 0;) {
    if (table[k].state.load() != 2) continue;
    if (::unlink(table[k].path.data()) != 0) ::rmdir(table[k].path.data());
  }
  const struct sigaction& before =
      signal_number == SIGINT ? Previous().interrupt : Previous().terminate;
  if (before.sa_handler != SIG_DFL && before.sa_handler != SIG_IGN && before.sa_handler != nullptr) {
    before.sa_handler(signal_number);  // e.g. the temporary-file cleanup, which re-raises
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void InstallHandlers() {
  const std::lock_guard<std::mutex> lock(InstallMutex());
  if (ActiveStagings()++ > 0) return;
  struct sigaction action {};
  action.sa_handler = RemoveStagedAndChain;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &Previous().interrupt);
  ::sigaction(SIGTERM, &action, &Previous().terminate);
  // An ignored signal stays ignored: the caller chose to survive it, so nothing may vanish.
  if (Previous().interrupt.sa_handler == SIG_IGN) ::sigaction(SIGINT, &Previous().interrupt, nullptr);
  if (Previous().terminate.sa_handler == SIG_IGN) ::sigaction(SIGTERM, &Previous().terminate, nullptr);
}

void RestoreHandlers() {
  const std::lock_guard<std::mutex> lock(InstallMutex());
  if (--ActiveStagings() > 0) return;
  ::sigaction(SIGINT, &Previous().interrupt, nullptr);
  ::sigaction(SIGTERM, &Previous().terminate, nullptr);
}

void ClearTable() {
  const std::size_t count = std::min(StagedCount().load(), kMaxStagedEntries);
  for (std::size_t k = 0; k < count; ++k) StagedTable()[k].state.store(0);
  StagedCount().store(0);
}

// SIGINT and SIGTERM held back while the folders are swapped; delivered when this ends.
class BlockTerminationSignals {
 public:
  BlockTerminationSignals() {
    sigemptyset(&blocked_);
    sigaddset(&blocked_, SIGINT);
    sigaddset(&blocked_, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &blocked_, &before_);
  }
  ~BlockTerminationSignals() { ::pthread_sigmask(SIG_SETMASK, &before_, nullptr); }
  BlockTerminationSignals(const BlockTerminationSignals&) = delete;
  BlockTerminationSignals& operator=(const BlockTerminationSignals&) = delete;

 private:
  sigset_t blocked_{};
  sigset_t before_{};
};

std::string SiblingName(const fs::path& target, const char* kind) {
  static std::atomic<unsigned> counter{0};
  return target.filename().string() + "." + std::to_string(::getpid()) + "." +
         std::to_string(counter++) + "." + kind;
}

}  // namespace

StagedDirectory::StagedDirectory(const std::string& target) {
  fs::path path = fs::absolute(target).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    path = fs::canonical(path, ec);
    if (ec) throw InputError(target + ": symbolic link to nothing (" + ec.message() + ")");
  }
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw InputError(target + ": exists and is not a folder");
  }
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw RunError("cannot create " + path.parent_path().string() + ": " + ec.message());
  target_ = path;
  staging_ = path.parent_path() / SiblingName(path, "staging");
  InstallHandlers();
  if (!fs::create_directory(staging_, ec) || ec) {
    RestoreHandlers();
    throw RunError("cannot create the staging folder " + staging_.string() + ": " +
                   (ec ? ec.message() : std::string("it exists")));
  }
  Register(staging_);
  if (fs::is_directory(status)) {
    fs::permissions(staging_, status.permissions(), ec);  // the new folder as open as the old
  }
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    ClearTable();
  }
  RestoreHandlers();
}

void StagedDirectory::Register(const fs::path& path) {
  const std::string text = path.string();
  const std::size_t slot = StagedCount().fetch_add(1);
  if (slot >= kMaxStagedEntries || text.size() >= kMaxStagedPath) return;
  StagedSlot& s = StagedTable()[slot];
  s.state.store(1);
  std::memcpy(s.path.data(), text.c_str(), text.size() + 1);
  s.state.store(2);
}

void StagedDirectory::CreateFolders(const fs::path& relative_folder) {
  fs::path at = staging_;
  for (const fs::path& part : relative_folder) {
    at /= part;
    std::error_code ec;
    if (fs::create_directory(at, ec)) {
      Register(at);
    } else if (ec) {
      throw RunError("cannot create " + (target_ / relative_folder).string() + ": " + ec.message());
    }
  }
}

void StagedDirectory::WriteFile(const std::string& relative, const std::string& content) {
  const fs::path rel = fs::path(relative).lexically_normal();
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..") {
    throw RunError("staged folder " + target_.string() + ": '" + relative +
                   "' is not a path inside it");
  }
  const std::string shown = (target_ / rel).string();
  CreateFolders(rel.parent_path());
  const fs::path path = staging_ / rel;
  Register(path);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw RunError("cannot write '" + shown + "': " + std::strerror(errno));
  errno = 0;
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool flushed = written && std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const int write_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    const int reason = write_errno != 0 ? write_errno : errno;
    throw RunError("cannot write '" + shown + "': " +
                   (reason != 0 ? std::strerror(reason) : "write failed"));
  }
}

void StagedDirectory::KeepOthers() {
  std::error_code ec;
  if (!fs::is_directory(target_, ec)) return;
  auto it = fs::recursive_directory_iterator(target_, ec);
  if (ec) throw RunError("cannot read the folder " + target_.string() + ": " + ec.message());
  for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) throw RunError("cannot read the folder " + target_.string() + ": " + ec.message());
    const fs::path rel = it->path().lexically_relative(target_);  // fs::relative would resolve links
    const fs::path to = staging_ / rel;
    const bool old_is_folder = it->is_directory() && !it->is_symlink();
    const fs::file_status there = fs::symlink_status(to);
    if (old_is_folder && fs::is_directory(there)) continue;  // a folder written into: merge
    if (fs::exists(there)) {
      // A file was written here (or a folder in the way of one): the old entry is replaced.
      if (old_is_folder) it.disable_recursion_pending();
      continue;
    }
    std::error_code step;
    if (it->is_symlink()) {
      fs::copy_symlink(it->path(), to, step);
    } else if (it->is_directory()) {
      fs::create_directory(to, it->path(), step);  // with the old folder's permissions
    } else {
      fs::create_hard_link(it->path(), to, step);
      if (step) {
        step.clear();
        fs::copy_file(it->path(), to, step);
      }
    }
    if (step) {
      throw RunError("cannot carry " + it->path().string() + " over into the new folder: " +
                     step.message());
    }
    Register(to);
  }
}

void StagedDirectory::Commit() {
  const fs::path old = target_.parent_path() / SiblingName(target_, "old");
  const BlockTerminationSignals blocked;
  std::error_code ec;
  const bool had_old = fs::exists(fs::symlink_status(target_, ec));
  if (had_old) {
    fs::rename(target_, old, ec);
    if (ec) throw RunError("cannot replace the folder " + target_.string() + ": " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::error_code back;
    if (had_old) fs::rename(old, target_, back);
    throw RunError("cannot replace the folder " + target_.string() + ": " + reason +
                   (back ? "; the old folder is left at " + old.string() + " (" + back.message() + ")"
                         : std::string("; the old folder is unchanged")));
  }
  committed_ = true;
  ClearTable();  // the staged entries are the target now: a signal must not remove them
  if (had_old) fs::remove_all(old, ec);
}

}  // namespace propsense::plant::internal
