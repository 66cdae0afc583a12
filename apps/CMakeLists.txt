# The `morphnav` command line: one binary, one file per subcommand (cmd_<name>.cpp).
add_executable(morphnav main.cpp cli_common.cpp cmd_profile.cpp)
target_link_libraries(morphnav PRIVATE morphnav::core morphnav::robot CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
morphnav_target_options(morphnav)
target_sources(morphnav PRIVATE cmd_map.cpp)
target_link_libraries(morphnav PRIVATE morphnav::mapping)
