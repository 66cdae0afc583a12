# Fuzz targets: each defines LLVMFuzzerTestOneInput(data, size).
#  - Always (with tests on): <name>_replay, a plain executable that feeds the corpus files and a
#    fixed number of deterministic pseudo-random / mutated inputs. It is a CTest labelled
#    `sanitize`, so it runs under ASan + UBSan in scripts/test.sh (the CI smoke run).
#  - With clang and -DMORPHNAV_BUILD_FUZZ=ON: <name>, a real libFuzzer binary (scripts/fuzz.sh).
#
# morphnav_add_fuzzer(<name> SOURCES ... DEPS ... [CORPUS dir])
function(morphnav_add_fuzzer name)
  cmake_parse_arguments(ARG "" "CORPUS" "SOURCES;DEPS" ${ARGN})
  if(MORPHNAV_BUILD_TESTS)
    add_executable(${name}_replay ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE ${ARG_DEPS})
    morphnav_target_options(${name}_replay)
    set(corpus_arg "")
    if(ARG_CORPUS)
      set(corpus_arg ${ARG_CORPUS})
    endif()
    add_test(NAME fuzz_replay.${name} COMMAND ${name}_replay 20000 ${corpus_arg})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS sanitize TIMEOUT 300)
    add_dependencies(morphnav_sanitize_tests ${name}_replay)
  endif()
  if(MORPHNAV_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${name} ${ARG_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  endif()
endfunction()

foreach(folder IN LISTS MORPHNAV_FOLDERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
