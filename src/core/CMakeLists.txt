morphnav_add_library(core
  SOURCES clock.cpp config.cpp frames.cpp geometry.cpp logging.cpp
  DEPS Eigen3::Eigen yaml-cpp spdlog::spdlog)
