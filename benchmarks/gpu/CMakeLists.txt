semap_add_benchmark(bench_gpu gpu_bench.cpp)
