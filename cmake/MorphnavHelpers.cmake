# Common compile options for every morphnav target.
function(morphnav_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(MORPHNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# libFuzzer builds: every library gets coverage instrumentation (the fuzz targets add the
# fuzzer runtime themselves), otherwise the fuzzer is blind to the code under test.
if(MORPHNAV_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(MORPHNAV_SANITIZE)
  # -O1 with line tables only (-g1): ASan's reports keep file:line, and the sanitizer tests
  # build in 954 s instead of 1684 s (-O2 -g) on this machine's 2 cores.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# morphnav_add_library(<folder> SOURCES ... DEPS ...): library morphnav_<folder>, alias morphnav::<folder>.
# Headers sit next to sources; include as "<folder>/<file>.hpp" (src/ is the include root).
function(morphnav_add_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(morphnav_${folder} ${ARG_SOURCES})
  add_library(morphnav::${folder} ALIAS morphnav_${folder})
  target_include_directories(morphnav_${folder} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(morphnav_${folder} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  morphnav_target_options(morphnav_${folder})
endfunction()

# morphnav_embed_text(<target> <symbol> <file>): compiles <file> into <target> as
#   std::string_view morphnav::embedded::<symbol>();  (declare it in the header that serves it)
# so that built-in profiles and scenarios need no files at run time.
function(morphnav_embed_text target symbol file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DSYMBOL=${symbol}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    COMMENT "Embedding ${file}")
  target_sources(${target} PRIVATE ${out})
endfunction()

# morphnav_add_test(<name> SOURCES ... DEPS ...): one GoogleTest executable registered with CTest.
function(morphnav_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MORPHNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MORPHNAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  morphnav_target_options(${name})
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
  # Tests labelled `sanitize` (parsers, codecs, simulator) also run in the ASan+UBSan tree.
  if("sanitize" IN_LIST ARG_LABELS)
    add_dependencies(morphnav_sanitize_tests ${name})
  endif()
endfunction()

# morphnav_collect_link_deps(<target> <out_var>): every target <target> links, transitively.
function(morphnav_collect_link_deps target out_var)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue t)
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libs ${t} ${prop})
      if(libs)
        list(APPEND queue ${libs})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen ${target})
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

# morphnav_forbid_links(<target> FORBIDDEN <targets>...): a configure error if <target> links any
# of them, directly or through another library (e.g. the executive reaching the simulator).
function(morphnav_forbid_links target)
  cmake_parse_arguments(ARG "" "" "FORBIDDEN" ${ARGN})
  morphnav_collect_link_deps(${target} deps)
  foreach(f IN LISTS ARG_FORBIDDEN)
    if(TARGET ${f})
      get_target_property(aliased ${f} ALIASED_TARGET)
      if(aliased)
        set(f ${aliased})
      endif()
    endif()
    if(f IN_LIST deps)
      message(FATAL_ERROR "${target} must not link ${f} (layering: see DESIGN.md); it links: ${deps}")
    endif()
  endforeach()
endfunction()
