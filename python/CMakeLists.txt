# The Python module: ehmsph._core (pybind11) and the package's Python files, laid out in
# <build dir>/python/ehmsph so that PYTHONPATH=<build dir>/python imports it.
set(EHM_PY_DIR ${CMAKE_BINARY_DIR}/python/ehmsph)
pybind11_add_module(ehmsph_core core_module.cpp)
set_target_properties(ehmsph_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${EHM_PY_DIR})
target_link_libraries(ehmsph_core PRIVATE ehm)

file(GLOB EHM_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehmsph/*.py)
set(EHM_PY_COPIES)
foreach(f ${EHM_PY_FILES})
    get_filename_component(name ${f} NAME)
    add_custom_command(OUTPUT ${EHM_PY_DIR}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${EHM_PY_DIR}/${name}
                       DEPENDS ${f})
    list(APPEND EHM_PY_COPIES ${EHM_PY_DIR}/${name})
endforeach()
add_custom_target(ehmsph_python ALL DEPENDS ${EHM_PY_COPIES} ehmsph_core)
