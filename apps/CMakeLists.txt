# The `morphnav` command line: one binary, one file per subcommand (cmd_<name>.cpp). It links
# the product libraries only. The benchmarks — with their peers (OMPL, Boost Graph, OpenCV's
# RGB-D odometries) and the test references they reuse — are `morphnav-bench`, a program of its
# own that `morphnav bench` runs; it is built only where the peers are installed.
add_library(morphnav_cli STATIC cli_common.cpp slam_export.cpp)
target_include_directories(morphnav_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(morphnav_cli PUBLIC morphnav::core morphnav::world morphnav::sim
                                          morphnav::slam morphnav::stack CLI11::CLI11
                                          nlohmann_json::nlohmann_json)
morphnav_target_options(morphnav_cli)

add_executable(morphnav main.cpp cmd_profile.cpp cmd_bench.cpp cmd_map.cpp cmd_plan_ground.cpp
  cmd_plan.cpp cmd_sim.cpp cmd_demo.cpp cmd_view.cpp cmd_slam.cpp cmd_slam_eval.cpp
  cmd_slam_export.cpp)
target_link_libraries(morphnav PRIVATE morphnav_cli morphnav::robot morphnav::mapping
                                       morphnav::planning morphnav::control morphnav::stack
                                       morphnav::bridge morphnav::slam)
morphnav_target_options(morphnav)

find_package(ompl QUIET)
find_package(Boost QUIET COMPONENTS graph)
find_package(OpenCV 4 QUIET COMPONENTS rgbd)
if(MORPHNAV_BUILD_BENCH AND ompl_FOUND AND Boost_GRAPH_FOUND AND OpenCV_FOUND)
  add_executable(morphnav_bench bench/bench_main.cpp bench/bench_result.cpp bench/ground_bench.cpp
    bench/mmprm_bench.cpp bench/slam_bench.cpp bench/stack_bench.cpp bench/gbench_suites.cpp)
  # The Google Benchmark suites of bench/ (object libraries; defined after this folder).
  target_link_libraries(morphnav_bench PRIVATE bench_mapping_suite bench_sim_suite
                                               bench_mavlink_codec_suite bench_mcu_codec_suite)
  set_target_properties(morphnav_bench PROPERTIES OUTPUT_NAME morphnav-bench)
  # The suites reuse the test references (random costmaps, the Boost Graph reference grid
  # search, the MM-PRM oracle cases): here, and only here.
  target_include_directories(morphnav_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests
                                                    ${PROJECT_SOURCE_DIR}/tests/planning)
  target_include_directories(morphnav_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
  target_link_libraries(morphnav_bench PRIVATE morphnav_cli morphnav::planning morphnav::control
                                               morphnav::mapping morphnav::stack Boost::graph
                                               ${OMPL_LIBRARIES} opencv_rgbd)
  morphnav_target_options(morphnav_bench)
  # `morphnav bench` finds it beside itself: building morphnav builds it too.
  add_dependencies(morphnav morphnav_bench)
else()
  message(WARNING "morphnav: benchmarks off, or OMPL, Boost Graph or OpenCV contrib (rgbd) not found: morphnav-bench, "
                  "the benchmarks against those peers, is not built (`morphnav bench` says so). "
                  "scripts/bootstrap.sh installs them.")
endif()
