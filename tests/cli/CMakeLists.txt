morphnav_add_test(test_cli
  SOURCES test_cli_profile.cpp test_cli_plan_ground.cpp test_cli_plan_lazy.cpp test_cli_slam_eval.cpp
          test_cli_demo.cpp test_cli_run_log.cpp test_cli_docs.cpp test_cli_inputs.cpp
  DEPS nlohmann_json::nlohmann_json morphnav::bridge)
target_compile_definitions(test_cli PRIVATE MORPHNAV_EXE="$<TARGET_FILE:morphnav>")
add_dependencies(test_cli morphnav)
