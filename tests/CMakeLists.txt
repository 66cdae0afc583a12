# Built by scripts/test.sh in the sanitizer tree: every test labelled `sanitize`.
add_custom_target(morphnav_sanitize_tests)

# One test executable per folder (tests/<folder>/CMakeLists.txt); folders not yet present are skipped.
foreach(folder IN LISTS MORPHNAV_FOLDERS ITEMS cli web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
