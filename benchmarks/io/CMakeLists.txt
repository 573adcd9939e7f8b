semap_add_benchmark(bench_io synth_bench.cpp)
