# benchmarks (Google Benchmark); each prints figures and ratios
