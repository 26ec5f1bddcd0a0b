# clutchopt::model — the physics, header-only and templated on the scalar type.
# It knows no solver, file or command line; it depends on the C++ standard library only.
add_library(clutchopt_model INTERFACE)
add_library(clutchopt::model ALIAS clutchopt_model)
set_target_properties(clutchopt_model PROPERTIES EXPORT_NAME model)
target_include_directories(clutchopt_model INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clutchopt>)
target_compile_features(clutchopt_model INTERFACE cxx_std_20)
install(TARGETS clutchopt_model EXPORT clutchoptTargets)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clutchopt/model
        FILES_MATCHING PATTERN "*.hpp")
