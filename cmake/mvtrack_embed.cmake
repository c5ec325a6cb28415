# mvtrack_embed_assets(TARGET <lib> DIR <folder>): compiles every file under <folder> into
# <lib> as a table of {path, bytes} (ui/embedded_assets.h), so the web apps need no install
# step and the binary can be copied anywhere. Paths are relative to <folder>, with '/'.
function(mvtrack_embed_assets)
  cmake_parse_arguments(ARG "" "TARGET;DIR" "" ${ARGN})
  file(GLOB_RECURSE asset_files CONFIGURE_DEPENDS "${ARG_DIR}/*")
  list(FILTER asset_files EXCLUDE REGEX "(/node_modules/|~$|\\.swp$)")
  list(SORT asset_files)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_assets_table.cc")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DDIR=${ARG_DIR} -DOUT=${out} "-DFILES=${asset_files}"
      -P "${PROJECT_SOURCE_DIR}/cmake/mvtrack_embed_script.cmake"
    DEPENDS ${asset_files} "${PROJECT_SOURCE_DIR}/cmake/mvtrack_embed_script.cmake"
    COMMENT "Embedding web assets from ${ARG_DIR}" VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE "${out}")
endfunction()
