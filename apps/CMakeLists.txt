# The `morphnav` command line: one binary, one file per subcommand (cmd_<name>.cpp).
add_executable(morphnav main.cpp cli_common.cpp cmd_profile.cpp cmd_bench.cpp
  bench/bench_result.cpp bench/ground_bench.cpp)
find_package(Boost REQUIRED COMPONENTS graph)
target_link_libraries(morphnav PRIVATE morphnav::core morphnav::robot morphnav::planning
                                       morphnav::control Boost::graph CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
morphnav_target_options(morphnav)
# Benchmarks reuse the test references (random costmaps, Boost Graph reference graph).
target_include_directories(morphnav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                                             ${PROJECT_SOURCE_DIR}/tests/planning)
target_sources(morphnav PRIVATE cmd_map.cpp cmd_plan_ground.cpp cmd_plan.cpp)
target_link_libraries(morphnav PRIVATE morphnav::mapping)
# `bench mmprm` compares the roadmap builder with OMPL's PRM (Debian libompl-dev; links only
# with Boost serialization / filesystem / system installed, see DESIGN.md).
find_package(ompl REQUIRED)
target_sources(morphnav PRIVATE bench/mmprm_bench.cpp)
target_include_directories(morphnav SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
target_link_libraries(morphnav PRIVATE ${OMPL_LIBRARIES} morphnav::world)
target_sources(morphnav PRIVATE cmd_sim.cpp cmd_demo.cpp bench/stack_bench.cpp cmd_view.cpp)
target_link_libraries(morphnav PRIVATE morphnav::stack morphnav::bridge)
target_sources(morphnav PRIVATE cmd_slam.cpp)
target_link_libraries(morphnav PRIVATE morphnav::slam)
target_sources(morphnav PRIVATE cmd_slam_eval.cpp)
target_link_libraries(morphnav PRIVATE morphnav::slam)
target_sources(morphnav PRIVATE cmd_slam_export.cpp)
target_link_libraries(morphnav PRIVATE morphnav::slam morphnav::sim)
# `bench slam` runs OpenCV contrib's RGB-D odometries as peers.
find_package(OpenCV 4 REQUIRED COMPONENTS rgbd)
target_sources(morphnav PRIVATE bench/slam_bench.cpp)
target_link_libraries(morphnav PRIVATE opencv_rgbd)
