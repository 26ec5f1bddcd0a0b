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
  src/bind_model.cpp)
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
