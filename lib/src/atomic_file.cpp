#include "sphv/atomic_file.hpp"

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace sphv {

namespace {

// The registry of temporary paths. A slot's state goes Free -> Writing (a
// thread owns it and copies the path) -> Live (the handler may unlink it) ->
// Free. The signal handler reads only Live slots; a path is never modified
// while its slot is Live, so the handler never sees a torn path.
enum SlotState : int { kFree = 0, kWriting = 1, kLive = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  char path[kMaxAtomicFilePath];
};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<const char*>::is_always_lock_free &&
                  std::atomic<std::size_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

std::array<Slot, kMaxOpenAtomicFiles> g_slots;

int register_temporary(const std::string& path) {
  if (path.size() + 1 > kMaxAtomicFilePath)
    throw std::runtime_error("cannot write " + path + ": path longer than " +
                             std::to_string(kMaxAtomicFilePath - 1) + " bytes");
  for (std::size_t s = 0; s < g_slots.size(); ++s) {
    int expected = kFree;
    if (g_slots[s].state.compare_exchange_strong(expected, kWriting)) {
      std::memcpy(g_slots[s].path, path.c_str(), path.size() + 1);
      g_slots[s].state.store(kLive, std::memory_order_release);
      return static_cast<int>(s);
    }
  }
  throw std::runtime_error("cannot write " + path + ": more than " +
                           std::to_string(kMaxOpenAtomicFiles) + " output files open at once");
}

void unregister_temporary(int slot) {
  if (slot >= 0) g_slots[static_cast<std::size_t>(slot)].state.store(kFree, std::memory_order_release);
}

std::atomic<const char*> g_interrupt_message{nullptr};
std::atomic<std::size_t> g_interrupt_message_length{0};  // strlen is not async-signal-safe

extern "C" void on_interrupt(int sig) {
  remove_registered_temporary_files();
  if (const char* m = g_interrupt_message.load()) {
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, m, g_interrupt_message_length.load());
  }
  // 128 + signal: the shell's convention (130 for SIGINT), cli/command.hpp kExitInterrupted.
  ::_exit(128 + sig);
}

}  // namespace

std::size_t remove_registered_temporary_files() noexcept {
  std::size_t removed = 0;
  for (auto& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == kLive && ::unlink(s.path) == 0) ++removed;
  return removed;
}

std::size_t registered_temporary_files() {
  std::size_t n = 0;
  for (auto& s : g_slots) n += s.state.load() == kLive;
  return n;
}

void install_interrupt_cleanup(const char* message) {
  g_interrupt_message_length.store(message ? std::strlen(message) : 0);
  g_interrupt_message.store(message);
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  // Block the other signal while one is handled: a second Ctrl-C must not
  // re-enter the handler halfway through.
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sa.sa_flags = 0;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  tmp_ = path_;
  tmp_ += ".tmp-" + std::to_string(::getpid());
  // Registered (absolute, in case the process changes directory) before the
  // file exists: an interrupt in between unlinks a missing file, harmlessly.
  std::error_code ec;
  const auto abs = std::filesystem::absolute(tmp_, ec);
  slot_ = register_temporary(ec ? tmp_.string() : abs.string());
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    unregister_temporary(slot_);
    throw std::runtime_error("cannot write " + path_.string() + ": cannot create file");
  }
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  // Unregistered only after the file is gone (or renamed): an interrupt in
  // between unlinks a missing path, harmlessly.
  unregister_temporary(slot_);
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("cannot write " + path_.string() + ": write failed");
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot write " + path_.string() + ": " + ec.message());
  committed_ = true;
  unregister_temporary(slot_);
  slot_ = -1;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace sphv
