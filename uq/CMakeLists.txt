# clutchopt::uq — uncertainty quantification mathematics: designs of experiments (Latin
# hypercube, Sobol nets), Sobol and Morris sensitivity estimators, sample statistics.
# Knows no files, study files or command line (tests/layering_test.cpp enforces it).
add_library(clutchopt_uq STATIC
  doe_sampling.cpp
  montecarlo_statistics.cpp
  sobol_indices.cpp)
add_library(clutchopt::uq ALIAS clutchopt_uq)
set_target_properties(clutchopt_uq PROPERTIES EXPORT_NAME uq)
target_include_directories(clutchopt_uq PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_uq PUBLIC clutchopt::model)
clutchopt_set_options(clutchopt_uq)
install(TARGETS clutchopt_uq EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/uq
        FILES_MATCHING PATTERN "*.hpp")
