add_executable(ehm_bench micro/bench_seepage.cpp)
target_link_libraries(ehm_bench PRIVATE ehm benchmark::benchmark)
