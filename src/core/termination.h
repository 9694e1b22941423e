// What a job killed by the scheduler leaves behind. Slurm (scancel, a time limit) sends SIGTERM
// before SIGKILL: the handler removes the temporary files of the outputs being written, prints one
// line saying what was finished (kept, whole, under final names) and dies of the signal. After
// SIGKILL nothing runs; the temporary names ("<final>.tmp.<pid>") never shadow a final name, and a
// rerun skips or redoes each output whole.
#pragma once

#include <string>

namespace cylhon {

/// \brief Installs the SIGTERM / SIGINT handler for `program` (e.g. "cylhon reconstruct").
void InstallTerminationHandler(const std::string& program);

/// \brief Records a temporary file being written; returns a slot for UntrackTemporary (-1 when the
/// table is full: that file is then only removed by its owner's destructor).
int TrackTemporary(const std::string& path);
void UntrackTemporary(int slot);

/// \brief Records an output (file or folder) that is complete under its final name.
void NoteFinished(const std::string& path);
/// \brief How many outputs NoteFinished has recorded in this process.
long FinishedCount();

}  // namespace cylhon
