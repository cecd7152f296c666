find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ehm_unit_tests
    unit/test_units.cpp
    unit/test_scenario.cpp
    unit/test_links.cpp
    unit/test_decomposition.cpp
    unit/test_seepage_operator.cpp
    unit/test_block_cholesky.cpp
    unit/test_implicit_solve.cpp
    unit/test_io.cpp
    unit/test_mechanics_kinematics.cpp
    unit/test_solid_dynamics.cpp
    unit/test_fracture.cpp
    unit/test_breakdown.cpp
    unit/test_coupling.cpp
    unit/test_contact.cpp
)
target_link_libraries(ehm_unit_tests PRIVATE ehm GTest::gtest_main PNG::PNG)
target_include_directories(ehm_unit_tests PRIVATE support)
target_compile_definitions(ehm_unit_tests PRIVATE EHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ehm_unit_tests PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=passive)

add_executable(ehm_verification_tests
    verification/test_column.cpp
    verification/test_five_spot.cpp
    verification/test_held_box.cpp
    verification/test_threads.cpp
    verification/test_solid_run.cpp
    verification/test_fracture_run.cpp
    verification/test_restart.cpp
    verification/test_coupled_run.cpp
    verification/test_consolidation.cpp
    verification/test_contact_run.cpp
    verification/test_breakdown_run.cpp
    verification/test_guards.cpp
)
target_link_libraries(ehm_verification_tests PRIVATE ehm GTest::gtest_main)
target_include_directories(ehm_verification_tests PRIVATE support)
target_compile_definitions(ehm_verification_tests PRIVATE EHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(ehm_verification_tests PROPERTIES LABELS verification ENVIRONMENT OMP_WAIT_POLICY=passive)

# The command line end to end: exit codes, error format, output folder.
add_test(NAME cli.end_to_end
         COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=passive
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:ehmsph> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.end_to_end PROPERTIES LABELS cli)

# Distributed runs give the files of one rank: np = 1 .. 4 oversubscribed, one thread each;
# a killed 2-rank run resumed on 2 and 3 ranks.
if(EHM_MPI)
    # Under the sanitizers every run is several times slower: a subset (the script's header).
    set(mpi_scope full)
    if(CMAKE_CXX_FLAGS MATCHES "fsanitize")
        set(mpi_scope quick)
    endif()
    # The frames' check reads them with numpy: the top level's interpreter (Debian's).
    find_package(Python3 COMPONENTS Interpreter)
    add_test(NAME mpi.rank_invariance
             COMMAND ${CMAKE_COMMAND} -E env EHMSPH_PYTHON=${Python3_EXECUTABLE}
                     bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/rank_invariance.sh
                     $<TARGET_FILE:ehmsph> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR} ${mpi_scope})
    # The longest test: started first, so that the others run beside it.
    set_tests_properties(mpi.rank_invariance PROPERTIES LABELS mpi COST 10000)
endif()

# The finite-difference reference as a tool, for the full-resolution validation script.
add_executable(five_spot_fd verification/tools/five_spot_fd.cpp)
target_link_libraries(five_spot_fd PRIVATE Eigen3::Eigen)
add_executable(solid_figures verification/tools/solid_figures.cpp)
target_link_libraries(solid_figures PRIVATE ehm)
target_include_directories(solid_figures PRIVATE support)

# The house limits on size (docs/developer.md): no function over 80 lines, no file over 600.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    add_test(NAME style.sizes
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_sizes.py
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(style.sizes PROPERTIES LABELS style)
endif()

# The Python module (tests/python, pytest from Debian): the module against the command line,
# the figures command, and every command of docs/guide.md.
if(EHM_PYTHON_MODULE)
    foreach(suite module figures guide)
        add_test(NAME python.${suite}
                 COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                         EHMSPH_CLI=$<TARGET_FILE:ehmsph> EHMSPH_BUILD=${CMAKE_BINARY_DIR}
                         OMP_WAIT_POLICY=passive
                         ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                         ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
        set_tests_properties(python.${suite} PROPERTIES LABELS python)
    endforeach()
endif()
