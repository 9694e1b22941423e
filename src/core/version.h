#pragma once

namespace cylhon {
/// \brief The project version, e.g. "0.1.0".
const char* Version();
/// \brief The git commit the binary was built from ("abc1234", "+dirty" when the tree had changes,
/// "unknown" outside a checkout).
const char* GitCommit();
}  // namespace cylhon
