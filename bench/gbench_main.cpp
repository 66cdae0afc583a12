// main() of the stand-alone Google Benchmark programs (bench_mapping, bench_sim, ...): their
// benchmarks are object libraries that morphnav-bench also links (`morphnav bench mapping`).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
