# morphnav::slam — RGB-D + IMU visual SLAM (front end, bag-of-words loop closure, Ceres pose
# graph), TUM datasets and trajectory evaluation. Depends on core, OpenCV and Ceres only: it
# knows nothing of the simulator or the executive.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d video)
find_package(Ceres 2 REQUIRED)
# The TUM dataset reader/writer and the camera model on their own (core + OpenCV only): the
# parser's tests and fuzz target run under ASan without building the SLAM and Ceres there.
set(slam_dataset_sources ${CMAKE_CURRENT_SOURCE_DIR}/tum_dataset.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/tum_dataset_io.cpp ${CMAKE_CURRENT_SOURCE_DIR}/camera_model.cpp)
morphnav_add_library(slam_dataset
  SOURCES ${slam_dataset_sources}
  DEPS morphnav::core ${OpenCV_LIBS})
target_include_directories(morphnav_slam_dataset SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Every other .cpp in this folder is part of the SLAM library (modules are added in parallel).
file(GLOB slam_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM slam_sources ${slam_dataset_sources})
morphnav_add_library(slam
  SOURCES ${slam_sources}
  DEPS morphnav::slam_dataset morphnav::core ${OpenCV_LIBS} Ceres::ceres)
target_include_directories(morphnav_slam SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
