// Closing an ONI recording safely in Debian's OpenNI2 file driver (io/oni.cpp's ReadOni).
//
//   OniPlayerHold hold;                        // the driver's player thread stops at its next usleep
//   if (!hold.WaitHeld(std::chrono::seconds(2))) ...;   // it is there (or the wait gave up)
//   depth.destroy(); color.destroy();          // its stream list changes while it is held
//   // ~OniPlayerHold: it goes on (then device.close() ends it)
//
// Debian's libOniFile player thread (PlayerDevice::MainLoop) walks the device's stream list without
// its lock before every step; with every stream stopped, each step is a 10 ms usleep. Destroying a
// stream while it walks the list frees the node it reads (a general protection fault inside
// libOniFile, seen in `make reproduce` under load; a sleep before destroying only made it rarer).
// The usleep between two walks is the loop's one safe point, so cylhon defines usleep itself
// (exported from every executable that links io: CMakeLists.txt, --export-dynamic-symbol=usleep):
// a call made from libOniFile while a hold lives waits there until the hold ends; every other call
// is libc's usleep as before.
#pragma once

#include <chrono>

namespace cylhon {

class OniPlayerHold {
 public:
  OniPlayerHold();
  ~OniPlayerHold();
  OniPlayerHold(const OniPlayerHold&) = delete;
  OniPlayerHold& operator=(const OniPlayerHold&) = delete;

  /// \brief Waits until a libOniFile thread is held at its usleep; false after `timeout` (no such
  /// call came: a driver that sleeps otherwise, or an executable that does not export usleep).
  bool WaitHeld(std::chrono::milliseconds timeout);
};

/// \brief How many times a libOniFile thread has been held since the process started (tests).
int OniPlayerThreadsHeld();

}  // namespace cylhon
