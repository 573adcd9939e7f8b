# Google Benchmark programs; see RESULTS.md
