// How freed memory goes back to the system, set once per process (the CLI's and the benchmarks'
// main):
//
//   KeepFreedMemoryForReuse();  // first thing in main
#pragma once

namespace cylhon {

/// \brief Keeps blocks of up to 32 MB that a frame frees for the next frame instead of giving them
/// back to the system. glibc maps every block above its mmap threshold (128 KB at start, then the
/// largest block freed so far) and unmaps it on free, and trims the heap above 2× that; a frame's
/// buffers (PCL's integral images, the views, the voxel tables: 1-4 MB each) were then mapped
/// afresh each frame, and on this VM the page faults took two thirds of a one-thread frame
/// (cpc_bench's room frame: 136 ms with glibc's defaults, 44 ms with this). The memory a process
/// holds grows by at most the blocks it frees and does not reuse. No effect without glibc.
void KeepFreedMemoryForReuse();

}  // namespace cylhon
