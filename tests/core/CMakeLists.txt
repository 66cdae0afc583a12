morphnav_add_test(test_core
  SOURCES test_geometry.cpp test_frames.cpp test_clock.cpp test_config.cpp
          test_huge_page_allocator.cpp test_portable_random.cpp
  DEPS morphnav::core
  LABELS sanitize)
