# libFuzzer targets (configure with CC=clang CXX=clang++ -DMORPHNAV_BUILD_FUZZ=ON).
foreach(folder IN LISTS MORPHNAV_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
