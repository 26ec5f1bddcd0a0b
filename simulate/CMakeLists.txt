# clutchopt::simulate — closed-loop systems, scenarios, integrators (RK4 templated on the
# scalar; SUNDIALS CVODES for double, with forward and adjoint sensitivities) and response
# metrics.
# Knows the model, not files.
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint)
add_library(clutchopt_simulate STATIC adaptive.cpp backward_problem.cpp fast_serial_vector.cpp)
add_library(clutchopt::simulate ALIAS clutchopt_simulate)
set_target_properties(clutchopt_simulate PROPERTIES EXPORT_NAME simulate)
target_include_directories(clutchopt_simulate PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_link_libraries(clutchopt_simulate PUBLIC clutchopt::model
  PRIVATE Eigen3::Eigen SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
clutchopt_set_options(clutchopt_simulate)
install(TARGETS clutchopt_simulate EXPORT clutchoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/simulate
        FILES_MATCHING PATTERN "*.hpp")
