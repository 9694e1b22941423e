#include "core/termination.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace cylhon {
namespace {

// Fixed tables, no allocation: the signal handler may only read them and call async-signal-safe
// functions (write, unlink, raise).
constexpr int kSlots = 64;
constexpr size_t kPathBytes = 1024;

struct Slot {
  std::atomic<bool> used{false};
  char path[kPathBytes] = {};
};
Slot g_slots[kSlots];
std::mutex g_slots_mutex;

// The last finished output, double-buffered so that the handler never reads a half-copied name.
char g_finished[2][kPathBytes] = {};
std::atomic<int> g_finished_current{-1};
std::atomic<long> g_finished_count{0};
std::mutex g_finished_mutex;
char g_program[128] = "cylhon";

void CopyTruncated(char* target, const std::string& text) {
  const size_t length = std::min(text.size(), kPathBytes - 1);
  std::memcpy(target, text.data(), length);
  target[length] = '\0';
}

void WriteAll(const char* text) {
  size_t length = std::strlen(text);
  while (length > 0) {
    const ssize_t count = ::write(STDERR_FILENO, text, length);
    if (count <= 0) return;
    text += count;
    length -= static_cast<size_t>(count);
  }
}

// Formats a non-negative number without printf (not async-signal-safe).
void WriteNumber(long value) {
  char digits[24];
  int at = 23;
  digits[at] = '\0';
  do {
    digits[--at] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value > 0 && at > 0);
  WriteAll(digits + at);
}

void OnTerminate(int signal_number) {
  int removed = 0;
  for (Slot& slot : g_slots) {
    if (slot.used.load() && ::unlink(slot.path) == 0) ++removed;
  }
  WriteAll(g_program);
  WriteAll(signal_number == SIGTERM ? ": terminated by SIGTERM; finished: "
                                    : ": interrupted; finished: ");
  WriteNumber(g_finished_count.load());
  WriteAll(" outputs complete under their final names");
  const int current = g_finished_current.load();
  if (current >= 0) {
    WriteAll(" (last: ");
    WriteAll(g_finished[current]);
    WriteAll(")");
  }
  WriteAll("; ");
  WriteNumber(removed);
  WriteAll(" unfinished temporary files removed; rerun the same command to do the rest\n");
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

}  // namespace

void InstallTerminationHandler(const std::string& program) {
  const size_t length = std::min(program.size(), sizeof(g_program) - 1);
  std::memcpy(g_program, program.data(), length);
  g_program[length] = '\0';
  struct sigaction action {};
  action.sa_handler = OnTerminate;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
}

int TrackTemporary(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (g_slots[i].used.load()) continue;
    CopyTruncated(g_slots[i].path, path);
    g_slots[i].used.store(true);
    return i;
  }
  return -1;
}

void UntrackTemporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  std::lock_guard<std::mutex> lock(g_slots_mutex);
  g_slots[slot].used.store(false);
}

void NoteFinished(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_finished_mutex);
  const int next = g_finished_current.load() == 0 ? 1 : 0;
  CopyTruncated(g_finished[next], path);
  g_finished_current.store(next);
  g_finished_count.fetch_add(1);
}

long FinishedCount() { return g_finished_count.load(); }

}  // namespace cylhon
