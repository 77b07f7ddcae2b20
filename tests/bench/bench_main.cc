// Entry point of twinpick_bench: every tests/bench/*.cc registers its benchmarks.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
