morphnav_add_library(world
  SOURCES world.cpp scenario.cpp
  DEPS morphnav::core morphnav::robot)
# Every shipped scenario is compiled in, so `morphnav demo` and `morphnav map NAME` need no files.
foreach(name cast_arena open_field platform gap_detour warehouse)
  morphnav_embed_text(morphnav_world ${name}_yaml ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml)
endforeach()
