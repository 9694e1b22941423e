// The benchmarks' main: the process's memory policy as the CLI's (core/memory.h), then Google
// Benchmark's own main.
#pragma once

#include <benchmark/benchmark.h>

#include "core/memory.h"

#define CYLHON_BENCHMARK_MAIN()                                       \
  int main(int argc, char** argv) {                                   \
    cylhon::KeepFreedMemoryForReuse();                                \
    benchmark::Initialize(&argc, argv);                               \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1; \
    benchmark::RunSpecifiedBenchmarks();                              \
    benchmark::Shutdown();                                            \
    return 0;                                                         \
  }
