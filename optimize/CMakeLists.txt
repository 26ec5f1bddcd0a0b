# clutchopt::optimize — design vectors, constraints over the travel, exact Jet gradients,
# NLopt (C++ API) and Ipopt (TNLP) drivers with multi-start, one result form.
# Knows the model and uq's sample statistics (the failure estimates of robust sizing);
# knows nothing of files, study files or the command line.
add_library(clutchopt_optimize STATIC
  calibration.cpp
  co_design.cpp
  design_sweeps.cpp
  gradient_check.cpp
  ipopt_driver.cpp
  nlopt_driver.cpp
  pid_tuning.cpp
  quasi_static_design.cpp
  robust_sizing.cpp
  robust_target.cpp
  solver.cpp)
add_library(clutchopt::optimize ALIAS clutchopt_optimize)
set_target_properties(clutchopt_optimize PROPERTIES EXPORT_NAME optimize)
target_include_directories(clutchopt_optimize PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_optimize PUBLIC clutchopt::model clutchopt::simulate Ceres::ceres Eigen3::Eigen
                      PRIVATE clutchopt::uq NLopt::nlopt PkgConfig::IPOPT)
clutchopt_set_options(clutchopt_optimize)
# CLUTCHOPT_UNITY_BUILD (CMakeLists.txt): 8 files per translation unit, as studies/ (why there).
set_target_properties(clutchopt_optimize PROPERTIES UNITY_BUILD ${CLUTCHOPT_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
# The over-travel sweeps in vector lanes (design_sweeps.cpp says why the option).
set_source_files_properties(design_sweeps.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno SKIP_UNITY_BUILD_INCLUSION ON)
install(TARGETS clutchopt_optimize EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/optimize
        FILES_MATCHING PATTERN "*.hpp")

# Pareto fronts (multi_objective, nsga2): pagmo 2.18's hypervolume, non-dominated sorting,
# crowding distance and genetic operators. Debian's libpagmo-dev ships pagmo-config.cmake
# (target Pagmo::pagmo, which brings Boost and Eigen).
find_package(pagmo 2.18 REQUIRED)
target_sources(clutchopt_optimize PRIVATE epsilon_constraint.cpp multi_objective.cpp nsga2.cpp quasi_static_multi_objective.cpp)
target_link_libraries(clutchopt_optimize PRIVATE Pagmo::pagmo)
target_sources(clutchopt_optimize PRIVATE closed_loop_multi_objective.cpp)
