// `cylhon info` on a single input file: each is read by the reader the stages use (and a config is
// validated against every section), so a bad file is refused here exactly as a stage would refuse
// it.
#pragma once

#include <string>

#include "io/oni_container.h"

namespace cylhon::cli {

/// \brief Parses the ONI container at `path` and decodes every depth frame (what ReadOni checks
/// before OpenNI2 plays the file); throws cylhon::Error naming the file.
oni::Container ValidateOniFile(const std::string& path);

/// \brief Prints what the file at `path` holds when its extension is one info reads on its own
/// (.oni, .pcd, .yml/.yaml calibration, .ini config, .svm model) and returns true; false for any
/// other extension (HDF5 stores are handled by cmd_info.cpp). Throws cylhon::Error naming the file.
bool InfoSingleFile(const std::string& path);

}  // namespace cylhon::cli
