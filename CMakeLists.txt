cmake_minimum_required(VERSION 3.25)
project(ehmsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EHM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EHM_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(EHM_BUILD_FUZZ "Build the libFuzzer targets (clang only; see fuzz/run.sh)" OFF)
option(EHM_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
option(EHM_WITH_MPI "Distributed runs through MPI when an MPI library is found" ON)
option(EHM_WITH_PETSC "Implicit seepage through PETSc (with MPI) when PETSc is found" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(ehm
    src/config/units.cpp
    src/config/schema.cpp
    src/config/schema_keys.cpp
    src/config/document.cpp
    src/config/scenario.cpp
    src/config/scenario_flow.cpp
    src/config/scenario_solid.cpp
    src/config/scenario_output.cpp
    src/geom/lattice.cpp
    src/geom/flaw.cpp
    src/links/cell_list.cpp
    src/links/link_list.cpp
    src/links/link_stencil.cpp
    src/boundary/ghosts.cpp
    src/seepage/seepage_model.cpp
    src/seepage/stable_step.cpp
    src/seepage/block_cholesky.cpp
    src/seepage/implicit_solver.cpp
    src/seepage/petsc_solver.cpp
    src/io/atomic_file.cpp
    src/io/vtu_writer.cpp
    src/io/png_writer.cpp
    src/io/bitmap_font.cpp
    src/io/curve_plot.cpp
    src/io/checkpoint.cpp
    src/io/checkpoint_pieces.cpp
    src/io/csv_log.cpp
    src/core/field_store.cpp
    src/time/schedule.cpp
    src/time/history_log.cpp
    src/time/stepper.cpp
    src/sim/line_sampler.cpp
    src/parallel/decomposition.cpp
    src/parallel/communicator.cpp
    src/parallel/halo.cpp
    src/mechanics/kinematics.cpp
    src/mechanics/internal_force.cpp
    src/mechanics/solid_model.cpp
    src/mechanics/link_contact.cpp
    src/fracture/weibull.cpp
    src/fracture/link_fracture.cpp
    src/sim/crack_analysis.cpp
    src/sim/breakdown.cpp
    src/coupling/seepage_force.cpp
    src/coupling/pore_pressure_force.cpp
    src/setup/slot_setup.cpp
    src/setup/seepage_setup.cpp
    src/sim/seepage_stepper.cpp
    src/sim/simulation.cpp
    src/sim/frame_helpers.cpp
    src/setup/solid_setup.cpp
    src/coupling/hydro_coupling.cpp
    src/sim/edge_tractions.cpp
    src/sim/solid_stage.cpp
    src/sim/fracture_stage.cpp
    src/sim/probe_output.cpp
    src/sim/head_bounds.cpp
    src/sim/seepage_stage.cpp
    src/sim/line_output.cpp
    src/sim/frame_writer.cpp
    src/sim/solid_run.cpp
    src/sim/progress.cpp
    src/sim/run_control.cpp
    src/sim/driver.cpp
)
target_include_directories(ehm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(ehm PUBLIC EHM_VERSION="${PROJECT_VERSION}")
target_link_libraries(ehm PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt
                                 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
                      PRIVATE PNG::PNG ZLIB::ZLIB)
target_compile_options(ehm PRIVATE -Wall -Wextra -Wpedantic)
# MPI (Debian's Open MPI) is included by src/parallel/communicator.cpp alone.
if(EHM_WITH_MPI)
    find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
    target_link_libraries(ehm PRIVATE MPI::MPI_CXX)
    target_compile_definitions(ehm PRIVATE EHM_HAVE_MPI)
    set(EHM_MPI ON)
else()
    message(STATUS "MPI not found (or EHM_WITH_MPI=OFF): one rank only")
endif()
# PETSc (Debian's petsc-dev, through pkg-config: Debian ships no CMake package for it) is
# included by src/seepage/petsc_solver.cpp alone; it needs the MPI it was built with.
if(EHM_WITH_PETSC AND MPI_CXX_FOUND)
    find_package(PkgConfig QUIET)
    if(PkgConfig_FOUND)
        pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc)
    endif()
endif()
if(PETSC_FOUND)
    target_link_libraries(ehm PRIVATE PkgConfig::PETSC)
    set_source_files_properties(src/seepage/petsc_solver.cpp PROPERTIES
                                COMPILE_DEFINITIONS EHM_HAVE_PETSC)
    message(STATUS "PETSc ${PETSC_VERSION}: implicit seepage under mpirun")
else()
    message(STATUS "PETSc not found (or EHM_WITH_PETSC=OFF, or no MPI): implicit seepage on one "
                   "rank only")
endif()
# The Python module links the library into a shared object.
set_target_properties(ehm PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(ehmsph app/main.cpp)
target_link_libraries(ehmsph PRIVATE ehm CLI11::CLI11)
target_compile_options(ehmsph PRIVATE -Wall -Wextra)

# Python: Debian's /usr/bin/python3 (whose numpy is Debian's), unless told otherwise; for the
# module and for the tests' scripts, in every build (the sanitized one has no module).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(EHM_BUILD_PYTHON)
    find_package(Python3 COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND AND Python3_FOUND)
        add_subdirectory(python)
        set(EHM_PYTHON_MODULE ON)
    else()
        message(STATUS "pybind11 or the Python headers not found: no Python module")
    endif()
endif()

if(EHM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(EHM_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
endif()
if(EHM_BUILD_FUZZ)
    add_subdirectory(fuzz)
endif()
