# clutchopt::analysis — what one case of a study computes, above the solvers and the
# sampling: the case outputs of the many-case kinds (quasi-static outputs, Problem 1's
# over-travel figures, closed-loop step metrics), their local sensitivities (Jets and
# central differences), and two-variable surfaces of a quasi-static output.
# Knows no files, study files or command line (tests/repository/layering_test.cpp enforces it); the
# study-file readers and writers of these results are in studies/io/.
clutchopt_add_library(analysis
  SOURCES case_outputs.cpp local_sensitivity.cpp surface.cpp
  PUBLIC clutchopt::model clutchopt::uq clutchopt::simulate clutchopt::optimize Ceres::ceres)
