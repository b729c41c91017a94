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
  src/planning_scene.cc
  src/constraint_atoms.cc
  src/atom_minima.cc
  src/atom_polynomials.cc
  src/interval_polynomial.cc
  src/surd_positivity.cc
  src/path_certificate.cc
  src/plan.cc
  src/solver_lock.cc
  src/maxmin_planner.cc
  src/sos_planner.cc src/sos_gram.cc src/sos_program.cc src/sos_csdp.cc
  src/pbvs_planner.cc
  src/pbvs_motion.cc
  src/pbvs_certification.cc
  src/qp_banded.cc
  src/planner.cc
  src/plan_pipeline.cc
  src/plan_samples.cc
)
add_library(vsplan::core ALIAS vsplan_core)
target_include_directories(vsplan_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsplan_core
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_calib3d PkgConfig::IPOPT csdp::csdp vsplan_warnings)
