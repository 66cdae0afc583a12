# One test executable per SLAM module; a module's test is added once its file exists.
foreach(name tum_dataset trajectory_eval pose_graph bow camera_model tracker slam_system cli_slam)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.cpp)
    set(labels "")
    if(name STREQUAL "tum_dataset")
      set(labels sanitize)  # a parser: also runs under ASan + UBSan
    endif()
    set(deps morphnav::slam)
    if(name STREQUAL "tum_dataset")
      set(deps morphnav::slam_dataset)
    endif()
    if(name STREQUAL "slam_system")
      list(APPEND deps morphnav::sim)  # sequences rendered by the simulator's camera
    endif()
    morphnav_add_test(test_slam_${name}
      SOURCES test_${name}.cpp
      DEPS ${deps}
      LABELS ${labels})
  endif()
endforeach()
