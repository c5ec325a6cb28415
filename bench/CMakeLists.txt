# Benchmarks: one Google Benchmark program per target; see README 'Performance'.
