# vsplan_core: the math. No I/O, no JSON, no sockets, no global state.
add_library(vsplan_core
  src/camera.cc
  src/rotation.cc
  src/two_view_geometry.cc
  src/essential.cc
  src/homography.cc
  src/rotation_only.cc
  src/model_selection.cc
  src/pnp.cc
  src/two_view_refinement.cc
  src/pose_estimation.cc
  src/synthetic_scene.cc
  src/polynomial.cc
  src/interval_minimum.cc
  src/camera_path.cc
  src/path_margins.cc
)
add_library(vsplan::core ALIAS vsplan_core)
target_include_directories(vsplan_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsplan_core
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_calib3d vsplan_warnings)
