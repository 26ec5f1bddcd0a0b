# The Python package `clutchopt` (issue 28): the pybind11 extension `_clutchopt` around the
# C++ libraries, and the pure-Python package python/clutchopt/ that is its documented
# interface. The build assembles the importable package in build/python/clutchopt/ (the .py
# files copied beside the extension), so `PYTHONPATH=build/python /usr/bin/python3 -c
# "import clutchopt"` works without installing; `cmake --install build --component python`
# copies it into the interpreter's site directory (CLUTCHOPT_PYTHON_INSTALL_DIR).
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/clutchopt)

# NO_EXTRAS: no link-time optimisation (minutes on 2 cores) and no strip; hidden visibility
# as pybind11 recommends.
pybind11_add_module(clutchopt_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/python_values.cpp
  src/bind_model.cpp
  src/bind_parameters.cpp
  src/bind_fit.cpp
  src/bind_simulate.cpp
  src/bind_optimize.cpp
  src/bind_study.cpp)
set_target_properties(clutchopt_python PROPERTIES
  OUTPUT_NAME _clutchopt
  LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(clutchopt_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(clutchopt_python PRIVATE clutchopt::studies Ceres::ceres)
clutchopt_set_options(clutchopt_python)

# The pure-Python files, copied at build time (an edit shows after the next build).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/clutchopt/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
                     DEPENDS ${source} VERBATIM)
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(clutchopt_python_package ALL DEPENDS ${package_copies})
add_dependencies(clutchopt_python clutchopt_python_package)

# Installation into the interpreter's site directory: Debian's /usr/bin/python3 reads
# /usr/local/lib/python3.X/dist-packages first (site.getsitepackages()[0]), where a root
# `pip install` would put a package.
if(NOT DEFINED CLUTCHOPT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import site; print(site.getsitepackages()[0])"
                  OUTPUT_VARIABLE site_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE site_result)
  if(NOT site_result EQUAL 0 OR site_dir STREQUAL "")
    set(site_dir ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(CLUTCHOPT_PYTHON_INSTALL_DIR ${site_dir} CACHE PATH "Where `cmake --install --component python` puts the clutchopt package")
endif()
install(TARGETS clutchopt_python LIBRARY DESTINATION ${CLUTCHOPT_PYTHON_INSTALL_DIR}/clutchopt COMPONENT python)
install(FILES ${package_sources} DESTINATION ${CLUTCHOPT_PYTHON_INSTALL_DIR}/clutchopt COMPONENT python)

# The pytest tests (python/tests/), one ctest entry per file, run with the built package
# (PYTHONPATH) and the CLI beside it (CLUTCHOPT_CLI: its outputs are the expected values),
# from the build folder. PYTHONDONTWRITEBYTECODE keeps __pycache__ out of the source tree.
if(CLUTCHOPT_BUILD_TESTS)
  set(python_test_environment
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "CLUTCHOPT_CLI=$<TARGET_FILE:clutchopt>"
    "CLUTCHOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CLUTCHOPT_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "CLUTCHOPT_CMAKE=${CMAKE_COMMAND}"
    "PYTHONDONTWRITEBYTECODE=1"
    "PYDEVD_DISABLE_FILE_VALIDATION=1")
  if(CLUTCHOPT_SANITIZE)
    # The test preset's module is instrumented with AddressSanitizer like the libraries it
    # links (building uninstrumented copies of them would double the build). An instrumented
    # shared object in an uninstrumented python needs ASan's runtime loaded first: LD_PRELOAD
    # of the compiler's libasan.so (UBSan's runtime loads with the module, as usual). And
    # libstdc++ with it: python links no C++ library, so when ASan starts it finds no
    # __cxa_throw to intercept, and the first C++ exception thrown in the module aborts with
    # "CHECK failed: asan_interceptors.cpp:320 ((__interception::real___cxa_throw)) != (0)".
    # LeakSanitizer is off in these processes: CPython does not free its own objects at exit
    # (code objects, types, the interpreter state), and LeakSanitizer reports them: 21 reports
    # for `import numpy` and one quasi_static call, 6 with PYTHONMALLOC=malloc (pymalloc's
    # arenas are not scanned otherwise). A suppression by the python binary would hide every
    # leak, since every stack passes through it. The libraries' leaks are checked by their
    # Catch2 tests, which run with detect_leaks=1.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6 OUTPUT_VARIABLE cxx_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_test_environment "LD_PRELOAD=${asan_runtime} ${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  file(GLOB python_test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${python_test_files})
    get_filename_component(stem ${test_file} NAME_WE)
    add_test(NAME python_${stem}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${stem} PROPERTIES ENVIRONMENT "${python_test_environment}" TIMEOUT 600)
  endforeach()
endif()
