# morphnav::slam — RGB-D + IMU visual SLAM (front end, bag-of-words loop closure, Ceres pose
# graph), TUM datasets and trajectory evaluation. Depends on core, OpenCV and Ceres only: it
# knows nothing of the simulator or the executive.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d video)
find_package(Ceres 2 REQUIRED)
# Every .cpp in this folder is part of the library (several modules are added in parallel).
file(GLOB slam_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
morphnav_add_library(slam
  SOURCES ${slam_sources}
  DEPS morphnav::core ${OpenCV_LIBS} Ceres::ceres)
target_include_directories(morphnav_slam SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
