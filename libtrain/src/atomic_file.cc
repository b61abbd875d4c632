#include "propsense/train/atomic_file.h"

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "propsense/train/error.h"

namespace propsense {
namespace {

constexpr std::uint64_t kDefaultInputFileLimitBytes = std::uint64_t{1} << 30;

std::string Describe(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The table of temporary files the signal handler removes: fixed storage, a state per slot
// (0 free, 1 being written, 2 registered), so the handler reads it without locks or allocation.
constexpr std::size_t kMaxTemporaryFiles = 64;
constexpr std::size_t kMaxTemporaryPath = 4096;
struct TemporarySlot {
  std::atomic<int> state{0};
  std::array<char, kMaxTemporaryPath> path{};
};
std::array<TemporarySlot, kMaxTemporaryFiles>& TemporaryTable() {
  static std::array<TemporarySlot, kMaxTemporaryFiles> table;
  return table;
}

extern "C" void RemoveTemporaryFilesAndReraise(int signal_number) {
  for (TemporarySlot& slot : TemporaryTable()) {
    if (slot.state.load() == 2) ::unlink(slot.path.data());
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// Writes content to a new temporary file for path; returns its name. Throws RunError (the
// temporary removed) when it cannot be written whole.
std::string WriteTemporary(const std::string& path, std::string_view content) {
  const std::string tmp = TemporaryPathFor(path);
  RegisterTemporaryFile(tmp);
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    UnregisterTemporaryFile(tmp);
    throw RunError("cannot write '" + path + "': " + reason);
  }
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    std::remove(tmp.c_str());
    UnregisterTemporaryFile(tmp);
    throw RunError("cannot write '" + path + "': write to temporary file failed");
  }
  return tmp;
}

void RenameInto(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    UnregisterTemporaryFile(tmp);
    throw RunError("cannot write '" + path + "': rename failed: " + reason);
  }
  UnregisterTemporaryFile(tmp);
}

}  // namespace

std::uint64_t InputFileLimitBytes() {
  const char* text = std::getenv("PROPSENSE_MAX_INPUT_BYTES");
  if (text == nullptr || *text == '\0') return kDefaultInputFileLimitBytes;
  std::uint64_t value = 0;
  const char* last = text + std::strlen(text);
  const auto result = std::from_chars(text, last, value, 10);
  if (result.ec != std::errc() || result.ptr != last || value == 0) {
    throw InputError(std::string("PROPSENSE_MAX_INPUT_BYTES '") + text +
                     "': expected a decimal byte count in [1, 18446744073709551615]");
  }
  return value;
}

int OpenRegularFileForReading(const std::string& path, std::uint64_t max_bytes,
                              std::uint64_t* size) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait for one forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    throw InputError(path + ": cannot open file for reading: " + std::strerror(errno));
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    throw InputError(path + ": cannot read file status: " + reason);
  }
  if (!S_ISREG(info.st_mode)) {
    ::close(fd);
    throw InputError(path + ": is " + Describe(info.st_mode) + ", expected a regular file");
  }
  const auto bytes = static_cast<std::uint64_t>(info.st_size);
  if (bytes > max_bytes) {
    ::close(fd);
    throw InputError(path + ": file of " + std::to_string(bytes) + " bytes exceeds the input limit of " +
                     std::to_string(max_bytes) + " bytes (PROPSENSE_MAX_INPUT_BYTES sets it)");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  if (size != nullptr) *size = bytes;
  return fd;
}

std::string ReadFileToString(const std::string& path) {
  return ReadFileToString(path, InputFileLimitBytes());
}

std::string ReadFileToString(const std::string& path, std::uint64_t max_bytes) {
  std::uint64_t size = 0;
  const int fd = OpenRegularFileForReading(path, max_bytes, &size);
  std::string text;
  text.resize(static_cast<std::size_t>(size));
  std::size_t have = 0;
  while (true) {
    if (have == text.size()) {
      // The file may have grown since fstat: read on, still within the limit.
      if (text.size() >= max_bytes) {
        char probe = 0;
        const ssize_t extra = ::read(fd, &probe, 1);
        if (extra > 0) {
          ::close(fd);
          throw InputError(path + ": file grew beyond the input limit of " + std::to_string(max_bytes) +
                           " bytes while being read");
        }
        break;
      }
      text.resize(static_cast<std::size_t>(
          std::min<std::uint64_t>(max_bytes, std::max<std::uint64_t>(4096, 2 * text.size()))));
    }
    const ssize_t got = ::read(fd, text.data() + have, text.size() - have);
    if (got < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      throw InputError(path + ": read error: " + reason);
    }
    if (got == 0) break;
    have += static_cast<std::size_t>(got);
  }
  ::close(fd);
  text.resize(have);
  return text;
}

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void RegisterTemporaryFile(const std::string& path) {
  if (path.size() >= kMaxTemporaryPath) return;
  for (TemporarySlot& slot : TemporaryTable()) {
    int expected = 0;
    if (slot.state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slot.path.data(), path.c_str(), path.size() + 1);
      slot.state.store(2);
      return;
    }
  }
}

void UnregisterTemporaryFile(const std::string& path) {
  for (TemporarySlot& slot : TemporaryTable()) {
    if (slot.state.load() == 2 && path == slot.path.data()) {
      slot.state.store(0);
      return;
    }
  }
}

void InstallTemporaryFileCleanup() {
  static std::atomic<bool> installed{false};
  if (installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = RemoveTemporaryFilesAndReraise;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void WriteFileAtomically(const std::string& path, std::string_view content) {
  RenameInto(WriteTemporary(path, content), path);
}

OutputFiles::~OutputFiles() {
  for (const Staged& s : staged_) {
    std::remove(s.temporary.c_str());
    UnregisterTemporaryFile(s.temporary);
  }
}

void OutputFiles::Stage(const std::string& path, std::string_view content) {
  const std::string tmp = WriteTemporary(path, content);
  staged_.push_back({path, tmp});
}

void OutputFiles::Commit() {
  // Each rename is atomic, the set is not: the previous version of every existing target is
  // kept as a hard link until all renames succeeded, so a failing rename k puts targets 0..k-1
  // back. SIGINT/SIGTERM wait until the set is whole (blocked, then delivered on return).
  sigset_t termination_signals, previous_mask;
  sigemptyset(&termination_signals);
  sigaddset(&termination_signals, SIGINT);
  sigaddset(&termination_signals, SIGTERM);
  const bool masked = ::pthread_sigmask(SIG_BLOCK, &termination_signals, &previous_mask) == 0;
  struct Committed {
    std::string path, backup;  // backup empty and !existed: the target was new
    bool existed = false;
  };
  std::vector<Committed> committed;
  auto restore_mask = [&] {
    if (masked) ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
  };
  try {
    while (!staged_.empty()) {
      const Staged s = staged_.front();
      std::string backup;
      struct stat existing {};
      const bool existed = ::lstat(s.path.c_str(), &existing) == 0;
      if (existed && S_ISREG(existing.st_mode)) {
        backup = s.path + ".bak." + std::to_string(::getpid()) + "." +
                 std::to_string(committed.size());
        if (::link(s.path.c_str(), backup.c_str()) != 0) backup.clear();  // cannot be restored
      }
      staged_.erase(staged_.begin());
      try {
        RenameInto(s.temporary, s.path);
      } catch (const RunError& e) {
        if (!backup.empty()) std::remove(backup.c_str());
        bool restored = true;
        for (auto c = committed.rbegin(); c != committed.rend(); ++c) {
          const bool ok =
              !c->backup.empty() ? std::rename(c->backup.c_str(), c->path.c_str()) == 0
              : c->existed       ? false  // replaced, and no link to its old version was possible
                                 : std::remove(c->path.c_str()) == 0;
          restored = restored && ok;
        }
        std::string names;
        for (const Committed& c : committed) names += (names.empty() ? "'" : ", '") + c.path + "'";
        std::string message = e.what();
        if (!committed.empty()) {
          message += restored ? "; the outputs written before it (" + names + ") were put back"
                              : "; the outputs written before it (" + names +
                                    ") could not all be put back";
        }
        throw RunError(message);
      }
      committed.push_back({s.path, backup, existed});
    }
  } catch (...) {
    restore_mask();
    throw;
  }
  for (const Committed& c : committed) {
    if (!c.backup.empty()) std::remove(c.backup.c_str());
  }
  restore_mask();
}

namespace {

namespace fs = std::filesystem;

// The absolute, lexically normalised path with symbolic links of its existing part resolved.
fs::path Normalised(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p;
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  return Normalised(a) == Normalised(b);
}

}  // namespace

void CheckOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const NamedPath& out = outputs[k];
    if (out.path.empty()) continue;
    struct stat info {};
    if (::stat(out.path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
      throw InputError(out.option + " '" + out.path + "': is a directory, expected a file path");
    }
    const fs::path folder = Normalised(out.path).parent_path();
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) {
      throw InputError(out.option + " '" + out.path + "': folder '" + folder.string() +
                       "' does not exist");
    }
    for (const NamedPath& in : inputs) {
      if (!in.path.empty() && SameFile(in.path, out.path)) {
        throw InputError(out.option + " '" + out.path + "' is the same file as " + in.option + " '" +
                         in.path + "': an output would overwrite an input");
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (!outputs[j].path.empty() && SameFile(outputs[j].path, out.path)) {
        throw InputError(out.option + " '" + out.path + "' is the same file as " + outputs[j].option +
                         " '" + outputs[j].path + "': two outputs would overwrite each other");
      }
    }
  }
}

}  // namespace propsense
