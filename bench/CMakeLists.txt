# Benchmarks: built, never run as tests. Run: build/bench/bench_warp [points]
add_executable(bench_warp bench_warp.c)
target_compile_options(bench_warp PRIVATE ${FOCUSLINE_WARNINGS})
target_link_libraries(bench_warp PRIVATE focusline ${MATH_LIBRARY})
