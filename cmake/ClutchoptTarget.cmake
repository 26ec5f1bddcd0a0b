# Shared compile settings for every clutchopt target: warnings, sanitizers.
function(clutchopt_set_options target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  # g++ 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string`
  # at -O2 and above (GCC bug 105329); it is not about our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  # Position-independent code (CLUTCHOPT_BUILD_PYTHON: the Python module links the
  # libraries): without semantic interposition GCC may still inline the functions a file
  # defines, as it does for -fPIE (docs/python.md, "Install").
  if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  if(CLUTCHOPT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CLUTCHOPT_SANITIZE)
    # UBSan without its alignment, null, object-size and pointer-overflow checks: on the
    # Jet-, Eigen- and Ceres-heavy translation units those put a check on every reference
    # binding and every pointer increment and are most of CI's build time (fit/fit.cpp,
    # g++ 12, -O1: 61 s of CPU with all of UBSan, 38 s without the first three, 30 s
    # without pointer-overflow too, 27 s with AddressSanitizer alone). AddressSanitizer
    # still reports every null dereference (SEGV) and every out-of-bounds access, which is
    # where an overflowing pointer would show; only misaligned access, harmless on x86-64,
    # goes unreported. The rest of UBSan stays on (signed overflow, shifts, bounds,
    # bool/enum loads, float-to-integer casts, vptr, unreachable, return, ...).
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize=alignment,null,object-size,pointer-overflow
                                             -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# clutchopt_add_library(NAME SOURCES file.cpp... [PUBLIC target...]): the static library
# clutchopt_NAME with its alias and export name clutchopt::NAME, the repository root as
# include root, the shared compile settings, and its install rules (the archive into the
# package's export set, its folder's headers under include/clutchopt/NAME). Used by uq/ and
# analysis/; the other libraries still spell the same steps out.
function(clutchopt_add_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC")
  add_library(clutchopt_${name} STATIC ${arg_SOURCES})
  add_library(clutchopt::${name} ALIAS clutchopt_${name})
  set_target_properties(clutchopt_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(clutchopt_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
  target_link_libraries(clutchopt_${name} PUBLIC ${arg_PUBLIC})
  clutchopt_set_options(clutchopt_${name})
  install(TARGETS clutchopt_${name} EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/${name}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()
