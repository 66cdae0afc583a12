# Benchmarks against peer libraries (Google Benchmark); see bench/README.md.
foreach(folder IN LISTS MORPHNAV_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
