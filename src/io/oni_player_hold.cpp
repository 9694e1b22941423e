#include "io/oni_player_hold.h"

#include <dlfcn.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <mutex>

namespace cylhon {
namespace {

struct HoldState {
  std::mutex mutex;
  std::condition_variable changed;
  // An OniPlayerHold lives. Changed under `mutex` (the waits' predicates read it), atomic so that
  // every usleep can test it without the lock.
  std::atomic<bool> holding{false};
  int waiting = 0;     // libOniFile threads waiting in usleep for it to end
  int held_total = 0;  // OniPlayerThreadsHeld()
};

HoldState& State() {
  static HoldState* state = new HoldState;  // never destroyed: usleep may run during exit
  return *state;
}

// True when `address` (a return address) lies in OpenNI2's file driver.
bool InOniFileDriver(const void* address) {
  Dl_info info{};
  if (dladdr(address, &info) == 0 || info.dli_fname == nullptr) return false;
  return std::strstr(info.dli_fname, "libOniFile") != nullptr;
}

int SleepMicroseconds(useconds_t microseconds) {
  timespec duration{static_cast<time_t>(microseconds / 1000000),
                    static_cast<long>(microseconds % 1000000) * 1000};
  return nanosleep(&duration, nullptr);  // -1 and errno EINTR when a signal interrupts, as usleep
}

}  // namespace

OniPlayerHold::OniPlayerHold() {
  HoldState& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  state.holding = true;
}

OniPlayerHold::~OniPlayerHold() {
  HoldState& state = State();
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    state.holding = false;
  }
  state.changed.notify_all();
}

bool OniPlayerHold::WaitHeld(std::chrono::milliseconds timeout) {
  HoldState& state = State();
  std::unique_lock<std::mutex> lock(state.mutex);
  return state.changed.wait_for(lock, timeout, [&] { return state.waiting > 0; });
}

int OniPlayerThreadsHeld() {
  HoldState& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  return state.held_total;
}

}  // namespace cylhon

// libc's usleep, except that a call from libOniFile waits while an OniPlayerHold lives (see the
// header). The executable exports it, so the driver's reference binds here.
extern "C" int usleep(useconds_t microseconds) {
  if (cylhon::State().holding && cylhon::InOniFileDriver(__builtin_return_address(0))) {
    cylhon::HoldState& state = cylhon::State();
    std::unique_lock<std::mutex> lock(state.mutex);
    if (state.holding) {
      ++state.waiting;
      ++state.held_total;
      state.changed.notify_all();
      state.changed.wait(lock, [&] { return !state.holding; });
      --state.waiting;
    }
  }
  return cylhon::SleepMicroseconds(microseconds);
}
