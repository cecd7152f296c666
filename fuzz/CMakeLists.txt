# libFuzzer target on the scenario parser and validator. Needs clang (libFuzzer ships with
# it); configure a build folder of its own, as fuzz/run.sh does:
#     cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DEHM_BUILD_FUZZ=ON \
#           -DEHM_BUILD_TESTS=OFF -DEHM_BUILD_BENCH=OFF
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EHM_BUILD_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(EHM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                   -fno-omit-frame-pointer -g)

# The parser's own copy of the config sources: no OpenMP, and toml++ and fmt compiled from
# their headers so that they are instrumented too (the Debian builds are shared libraries made
# by g++, invisible to the fuzzer's coverage and to the sanitizers).
add_library(ehm_config_fuzz STATIC
    ${PROJECT_SOURCE_DIR}/src/config/units.cpp
    ${PROJECT_SOURCE_DIR}/src/config/schema.cpp
    ${PROJECT_SOURCE_DIR}/src/config/schema_keys.cpp
    ${PROJECT_SOURCE_DIR}/src/config/document.cpp
    ${PROJECT_SOURCE_DIR}/src/config/scenario.cpp
    ${PROJECT_SOURCE_DIR}/src/config/scenario_flow.cpp
    ${PROJECT_SOURCE_DIR}/src/config/scenario_solid.cpp
    ${PROJECT_SOURCE_DIR}/src/config/scenario_output.cpp
)
target_include_directories(ehm_config_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(ehm_config_fuzz PUBLIC TOML_HEADER_ONLY=1)
target_link_libraries(ehm_config_fuzz PUBLIC Eigen3::Eigen fmt::fmt-header-only)
# Not tomlplusplus::tomlplusplus: that target forces TOML_HEADER_ONLY=0 (its headers are found
# in the system include folder all the same).
# The library gets coverage instrumentation only; the fuzzer's main comes with the executable.
target_compile_options(ehm_config_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

add_executable(ehm_fuzz_scenario scenario_fuzzer.cpp)
target_link_libraries(ehm_fuzz_scenario PRIVATE ehm_config_fuzz)
target_compile_options(ehm_fuzz_scenario PRIVATE ${EHM_FUZZ_FLAGS})
target_link_options(ehm_fuzz_scenario PRIVATE ${EHM_FUZZ_FLAGS})
