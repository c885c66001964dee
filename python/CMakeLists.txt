# The Python package droptort: the pybind11 module _droptort and the pure-Python files beside
# it, assembled in <build>/python/droptort so that PYTHONPATH=<build>/python imports it, and
# installed with `cmake --install <build> --component python` into DROPTORT_PYTHON_SITE.
if(NOT Python3_FOUND)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
endif()
find_package(pybind11 CONFIG REQUIRED)

# The interpreter's own site folder for installed packages (Debian: /usr/local/lib/python3.X/
# dist-packages, not the package manager's /usr/lib/python3/dist-packages; a venv: its own).
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE _droptort_site OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _droptort_site)
  set(_droptort_site "${Python3_SITEARCH}")
endif()
set(DROPTORT_PYTHON_SITE "${_droptort_site}" CACHE PATH
    "Where `cmake --install --component python` puts the droptort package")
set(package_dir "${CMAKE_BINARY_DIR}/python/droptort")

# NO_EXTRAS: no LTO or stripping of its own, so the module runs the very objects the CLI links.
pybind11_add_module(_droptort NO_EXTRAS droptort_module.cpp search_bindings.cpp)
target_link_libraries(_droptort PRIVATE droptort_experiments)
droptort_glue(_droptort)
target_include_directories(_droptort PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(_droptort PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${package_dir}")

set(py_files __init__.py _core.py _util.py medium.py simulation.py session.py experiments.py plot.py)
set(py_outputs)
foreach(f IN LISTS py_files)
  add_custom_command(OUTPUT "${package_dir}/${f}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/droptort/${f}" "${package_dir}/${f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/droptort/${f}")
  list(APPEND py_outputs "${package_dir}/${f}")
endforeach()
add_custom_target(droptort_python_files ALL DEPENDS ${py_outputs})
add_dependencies(_droptort droptort_python_files)

# Only on request (--component python): a plain `cmake --install --prefix P` stays inside P.
install(TARGETS _droptort LIBRARY DESTINATION "${DROPTORT_PYTHON_SITE}/droptort" COMPONENT python EXCLUDE_FROM_ALL)
list(TRANSFORM py_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/droptort/")
install(FILES ${py_files} DESTINATION "${DROPTORT_PYTHON_SITE}/droptort" COMPONENT python EXCLUDE_FROM_ALL)
