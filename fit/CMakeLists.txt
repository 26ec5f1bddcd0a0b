# clutchopt::fit — force-travel test data, curve forms and their Ceres least-squares fits
# with uncertainty. Knows the model (it fills DiaphragmParams) but no file system, no CLI:
# data arrive as text, results leave as FitResult.
add_library(clutchopt_fit STATIC
  force_travel_data.cpp
  statistics.cpp
  polynomial_basis.cpp
  row_block_qr.cpp
  polynomial_huber.cpp
  levenberg_marquardt.cpp
  curve_forms.cpp
  gradient_check.cpp
  fit.cpp)
add_library(clutchopt::fit ALIAS clutchopt_fit)
set_target_properties(clutchopt_fit PROPERTIES EXPORT_NAME fit)
target_include_directories(clutchopt_fit PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_fit PUBLIC clutchopt::model Ceres::ceres Eigen3::Eigen)
clutchopt_set_options(clutchopt_fit)

# The generator of the sample diaphragm curves in data/ (see data/README.md).
add_executable(clutchopt_generate_diaphragm_data ${PROJECT_SOURCE_DIR}/data/generate_diaphragm_data.cpp)
target_link_libraries(clutchopt_generate_diaphragm_data PRIVATE clutchopt::fit)
clutchopt_set_options(clutchopt_generate_diaphragm_data)

install(TARGETS clutchopt_fit EXPORT clutchoptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/fit
        FILES_MATCHING PATTERN "*.hpp")
