// Errors a user can cause (bad file, bad config value, empty cloud). The CLI prints what() as one line
// on stderr and exits 1; programmer errors are CYLHON_CHECKs and abort.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cylhon {

/// \brief A problem with the user's input: what() names the file, key or frame and the expected form.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// \brief Bad usage of the command line (exit status 2).
class UsageError : public Error {
 public:
  using Error::Error;
};

/// \brief A stage that is listed but not built yet (exit status 2).
class NotBuiltError : public UsageError {
 public:
  using UsageError::UsageError;
};

}  // namespace cylhon

#define CYLHON_CHECK(condition)                                                            \
  do {                                                                                     \
    if (!(condition)) {                                                                    \
      std::fprintf(stderr, "%s:%d: internal check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
