# Pure mathematics: no I/O, no JSON, no HTTP, no SQLite.
find_package(Ceres REQUIRED)
add_library(handeye_solver
  geometry.cc
  dual_quaternion.cc
  motions.cc
  motion_selection.cc
  simulation.cc
  scara_simulation.cc
  motion_quaternions.cc
  park_martin.cc
  chebyshev_lp.cc
  idq.cc
  cdq.cc
  tsai_lenz.cc
  residuals.cc
  degeneracy.cc
  hand_eye.cc
  calibrate.cc
  pose_forms.cc
  noise_model.cc
  refine.cc
  pose_information.cc
  verification.cc
  view.cc
  four_axis.cc
  axis_manifold.cc
  suggest.cc
  refine_problem.cc
  eiv_stop_cost.cc
  noise_estimation.cc
  units_check.cc
  timed_pose.cc
  pose_interpolation.cc
  time_offset.cc
  time_offset_fit.cc
  stream_selection.cc
  stream_simulation.cc
  stream.cc
)
target_include_directories(handeye_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_solver PUBLIC Eigen3::Eigen PRIVATE PkgConfig::CLP Ceres::ceres
                      handeye_warnings)
handeye_precompile(handeye_solver <Eigen/Dense> <Eigen/Geometry> <algorithm> <cmath> <optional>
                   <span> <string> <vector>)
