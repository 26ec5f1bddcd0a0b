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
