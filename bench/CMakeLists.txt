add_executable(ehm_bench micro/bench_seepage.cpp micro/bench_solid.cpp micro/bench_coupled.cpp
                         micro/bench_bandwidth.cpp)
target_link_libraries(ehm_bench PRIVATE ehm benchmark::benchmark)
