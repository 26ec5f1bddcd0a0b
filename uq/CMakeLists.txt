# clutchopt::uq — uncertainty quantification mathematics: designs of experiments (Latin
# hypercube, Sobol nets), Sobol and Morris sensitivity estimators, sample statistics
# (quantiles, Clopper-Pearson, histograms), and the uncertain-input sampler (a fit's
# covariance factor, tolerance draws, the scalar inputs they may name).
# Knows no files, study files or command line (tests/repository/layering_test.cpp enforces it); the
# fit library only for the Almen-Laszlo form's diaphragm fields.
clutchopt_add_library(uq
  SOURCES doe_sampling.cpp montecarlo_statistics.cpp parameter_target.cpp sobol_indices.cpp uncertain_inputs.cpp
  PUBLIC clutchopt::model clutchopt::fit Eigen3::Eigen)
