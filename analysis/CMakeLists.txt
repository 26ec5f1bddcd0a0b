# clutchopt::analysis — what one case of a study computes, above the solvers and the
# sampling: the case outputs of the many-case kinds (quasi-static outputs, Problem 1's
# over-travel figures, closed-loop step metrics), their local sensitivities (Jets and
# central differences), and two-variable surfaces of a quasi-static output.
# Knows no files, study files or command line (tests/layering_test.cpp enforces it); the
# study-file readers and writers of these results are in studies/io/.
add_library(clutchopt_analysis STATIC
  case_outputs.cpp
  local_sensitivity.cpp
  surface.cpp)
add_library(clutchopt::analysis ALIAS clutchopt_analysis)
set_target_properties(clutchopt_analysis PROPERTIES EXPORT_NAME analysis)
target_include_directories(clutchopt_analysis PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_analysis PUBLIC clutchopt::model clutchopt::uq clutchopt::simulate clutchopt::optimize
                      Ceres::ceres)
clutchopt_set_options(clutchopt_analysis)
install(TARGETS clutchopt_analysis EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/analysis
        FILES_MATCHING PATTERN "*.hpp")
