# benchmarks land here
