# clutchopt::uq — uncertainty quantification mathematics: designs of experiments (Latin
# hypercube, Sobol nets), Sobol and Morris sensitivity estimators, sample statistics
# (quantiles, Clopper-Pearson, histograms), and the uncertain-input sampler (a fit's
# covariance factor, tolerance draws, the scalar inputs they may name).
# Knows no files, study files or command line (tests/layering_test.cpp enforces it); the
# fit library only for the Almen-Laszlo form's diaphragm fields.
add_library(clutchopt_uq STATIC
  doe_sampling.cpp
  montecarlo_statistics.cpp
  parameter_target.cpp
  sobol_indices.cpp
  uncertain_inputs.cpp)
add_library(clutchopt::uq ALIAS clutchopt_uq)
set_target_properties(clutchopt_uq PROPERTIES EXPORT_NAME uq)
target_include_directories(clutchopt_uq PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_uq PUBLIC clutchopt::model clutchopt::fit Eigen3::Eigen)
clutchopt_set_options(clutchopt_uq)
install(TARGETS clutchopt_uq EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/uq
        FILES_MATCHING PATTERN "*.hpp")
