# The report page (studies/io/report_page.hpp) in clutchopt_studies, its script and style
# compiled in from report_page_assets/. Included by studies/CMakeLists.txt.
set(CLUTCHOPT_REPORT_PAGE_ASSETS
  ${CMAKE_CURRENT_LIST_DIR}/report_page_assets/report.js
  ${CMAKE_CURRENT_LIST_DIR}/report_page_assets/report.css)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_page_assets.cpp
  COMMAND ${CMAKE_COMMAND}
    -DSCRIPT=${CMAKE_CURRENT_LIST_DIR}/report_page_assets/report.js
    -DSTYLE=${CMAKE_CURRENT_LIST_DIR}/report_page_assets/report.css
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/report_page_assets.cpp
    -P ${CMAKE_CURRENT_LIST_DIR}/embed_report_page_assets.cmake
  DEPENDS ${CLUTCHOPT_REPORT_PAGE_ASSETS} ${CMAKE_CURRENT_LIST_DIR}/embed_report_page_assets.cmake
  COMMENT "Embedding the report page's script and style"
  VERBATIM)
target_sources(clutchopt_studies PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/csv_table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report_page.cpp
  ${CMAKE_CURRENT_LIST_DIR}/results_index.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_page_assets.cpp)
# The generated file is large and shares nothing with the library's other files.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/report_page_assets.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
