# What people look at and connect to: the MCAP log writer (Foxglove schemas, JSON), our checking
# MCAP reader, and report.html (the web/report page bundled at build time).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

morphnav_add_library(bridge
  SOURCES mcap_writer.cpp mcap_reader.cpp foxglove.cpp html_report.cpp report_assets.cpp http_file_server.cpp
  DEPS morphnav::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

# The report page: web/report built with its own esbuild (node_modules from `npm ci`, which
# scripts/bootstrap.sh runs) into this build tree, then .incbin'd by report_assets.cpp.
set(report_dir ${PROJECT_SOURCE_DIR}/web/report)
find_program(MORPHNAV_NODE node)
if(MORPHNAV_NODE AND EXISTS ${report_dir}/node_modules/esbuild)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/report)
  file(GLOB_RECURSE report_sources CONFIGURE_DEPENDS ${report_dir}/src/*)
  add_custom_command(
    OUTPUT ${out}/report.js ${out}/report.css
    COMMAND ${MORPHNAV_NODE} ${report_dir}/build.mjs --outdir ${out}
    DEPENDS ${report_sources} ${report_dir}/build.mjs ${report_dir}/package-lock.json
    COMMENT "Bundling the report page (web/report)")
  add_custom_target(morphnav_report_bundle DEPENDS ${out}/report.js ${out}/report.css)
  add_dependencies(morphnav_bridge morphnav_report_bundle)
  set_source_files_properties(report_assets.cpp PROPERTIES
    OBJECT_DEPENDS "${out}/report.js;${out}/report.css"
    COMPILE_DEFINITIONS "MORPHNAV_REPORT_JS=\"${out}/report.js\";MORPHNAV_REPORT_CSS=\"${out}/report.css\"")
  message(STATUS "morphnav: report.html page bundled from web/report")
else()
  message(WARNING "morphnav: Node.js or web/report/node_modules missing: runs write no report.html "
                  "(run scripts/bootstrap.sh, then configure again)")
endif()
