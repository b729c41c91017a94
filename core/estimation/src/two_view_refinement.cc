#include "two_view_refinement.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>

#include "levenberg_marquardt.h"
#include "vsplan/core/geometry/rotation.h"

namespace vsplan {

namespace {

// Small matrices bounded by the largest blocks (camera 8, point 3): stack
// storage, no allocation in the inner loop.
using CameraMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;
using CameraVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
using PointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
using CameraPointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, 8, 3>;
using ResidualCameraMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 8>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Marquardt scaling: damp each diagonal entry in proportion to itself.
template <class Matrix>
void Damp(Matrix* normal_matrix, double damping) {
  for (int i = 0; i < normal_matrix->rows(); ++i) {
    (*normal_matrix)(i, i) += damping * std::max((*normal_matrix)(i, i), 1e-9);
  }
}

struct PointBlock {
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity();     // J_point^T J_point
  CameraPointMatrix W;                                 // J_camera^T J_point
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  // -J_point^T r
};

struct NormalBlocks {
  bool valid = true;  // false when a point cannot be projected
  CameraMatrix U;     // J_camera^T J_camera
  CameraVector gradient_camera;
  std::vector<PointBlock> points;
};

struct TwoViewStep {
  CameraVector camera;              // rotation (3), translation tangent (0 or 2), plane (0 or 3)
  std::vector<PointVector> points;  // 2 (ray tangent) or 3 each
};

class TwoViewProblem {
 public:
  TwoViewProblem(const TwoViewObservations& observations, TranslationModel model)
      : observations_(observations), model_(model) {}

  double Cost(const TwoViewState& state) const {
    double cost = 0.0;
    for (int j : observations_.indices) {
      cost += TwoViewResidual(*observations_.camera, state.R_initial_desired, state.t_initial_desired,
                              state.points_initial[j], (*observations_.pixels_initial)[j],
                              (*observations_.pixels_desired)[j])
                  .squaredNorm();
    }
    return std::isfinite(cost) ? cost : kInfinity;
  }

  // The Gauss–Newton blocks at `state`, undamped; rebuilt only when the state
  // changed (a rejected step retries the same state with more damping).
  const NormalBlocks& Blocks(const TwoViewState& state) const {
    const bool same = cached_ && cached_state_.R_initial_desired == state.R_initial_desired &&
                      cached_state_.t_initial_desired == state.t_initial_desired &&
                      cached_state_.plane_initial == state.plane_initial &&
                      cached_state_.points_initial == state.points_initial;
    if (!same) {
      cached_blocks_ = BuildBlocks(state);
      cached_state_ = state;
      cached_ = true;
    }
    return cached_blocks_;
  }

  std::optional<TwoViewStep> SolveStep(const TwoViewState& state, double damping) const {
    const NormalBlocks& blocks = Blocks(state);
    if (!blocks.valid) return std::nullopt;
    const int camera_dof = CameraDof();
    CameraMatrix reduced = blocks.U;
    Damp(&reduced, damping);
    CameraVector reduced_rhs = blocks.gradient_camera;
    std::vector<Eigen::Matrix3d> V_inverse(blocks.points.size());
    for (int j : observations_.indices) {
      const PointBlock& point = blocks.points[j];
      Eigen::Matrix3d V = point.V;
      Damp(&V, damping);
      V_inverse[j] = V.inverse();
      const CameraPointMatrix WV = point.W * V_inverse[j];
      reduced.noalias() -= WV * point.W.transpose();
      reduced_rhs.noalias() -= WV * point.gradient;
    }
    TwoViewStep step;
    step.camera = reduced.ldlt().solve(reduced_rhs);
    if (!step.camera.allFinite() || step.camera.size() != camera_dof) return std::nullopt;
    step.points.resize(blocks.points.size());
    for (int j : observations_.indices) {
      const PointBlock& point = blocks.points[j];
      const Eigen::Vector3d delta = V_inverse[j] * (point.gradient - point.W.transpose() * step.camera);
      step.points[j] = delta.head(PointDof());
    }
    return step;
  }

  TwoViewState Apply(const TwoViewState& state, const TwoViewStep& step) const {
    TwoViewState next = state;
    next.R_initial_desired = state.R_initial_desired * ExpSO3(step.camera.head<3>());
    if (model_ != TranslationModel::kZero) {
      const Eigen::Vector3d t = state.t_initial_desired.normalized();
      next.t_initial_desired = (t + TangentBasis(t) * step.camera.segment<2>(3)).normalized();
    }
    if (model_ == TranslationModel::kPlanar) next.plane_initial = state.plane_initial + step.camera.tail<3>();
    for (int j : observations_.indices) {
      const Eigen::Vector3d& point = state.points_initial[j];
      if (model_ == TranslationModel::kUnitNorm) {
        next.points_initial[j] = point + step.points[j];
        continue;
      }
      const Eigen::Vector3d g = point.normalized();
      const Eigen::Vector3d ray = (g + TangentBasis(g) * step.points[j]).normalized();
      next.points_initial[j] =
          model_ == TranslationModel::kZero ? ray : Eigen::Vector3d(ray / next.plane_initial.dot(ray));
    }
    return next;
  }

  double StepNorm(const TwoViewStep& step) const {
    double squared = step.camera.squaredNorm();
    for (int j : observations_.indices) squared += step.points[j].squaredNorm();
    return std::sqrt(squared);
  }

  double StateNorm(const TwoViewState& state) const {
    double squared = 1.0 + state.t_initial_desired.squaredNorm();
    for (int j : observations_.indices) squared += state.points_initial[j].squaredNorm();
    return std::sqrt(squared);
  }

 private:
  // Per-point blocks, padded to three point parameters: a ray-tangent point
  // (2 parameters) gets V(2, 2) = 1 and zero couplings, so its third
  // increment is zero and every inverse is a fixed-size 3x3 one.
  NormalBlocks BuildBlocks(const TwoViewState& state) const {
    const int camera_dof = CameraDof();
    const int point_dof = PointDof();
    const Eigen::Matrix<double, 3, 2> translation_basis = TangentBasis(state.t_initial_desired.normalized());
    NormalBlocks blocks;
    blocks.U = CameraMatrix::Zero(camera_dof, camera_dof);
    blocks.gradient_camera = CameraVector::Zero(camera_dof);
    blocks.points.resize(state.points_initial.size());
    for (int j : observations_.indices) {
      const Eigen::Vector3d& point = state.points_initial[j];
      Eigen::Matrix<double, 4, 9> J;
      if (!TwoViewResidualJacobian(*observations_.camera, state.R_initial_desired, state.t_initial_desired, point,
                                   &J)) {
        blocks.valid = false;
        return blocks;
      }
      const Eigen::Vector4d r =
          TwoViewResidual(*observations_.camera, state.R_initial_desired, state.t_initial_desired, point,
                          (*observations_.pixels_initial)[j], (*observations_.pixels_desired)[j]);
      ResidualCameraMatrix J_camera(4, camera_dof);
      J_camera.leftCols(3) = J.leftCols(3);
      if (camera_dof >= 5) J_camera.middleCols(3, 2) = J.middleCols(3, 3) * translation_basis;
      Eigen::Matrix<double, 4, 3> J_point = Eigen::Matrix<double, 4, 3>::Zero();
      if (model_ == TranslationModel::kPlanar) {
        // p = g / (w^T g) for the ray g = p / |p|: dp/dw = -p p^T and, for a
        // tangent step of g, dp/dg = (I - p w^T) / (w^T g).
        const Eigen::Vector3d& w = state.plane_initial;
        const Eigen::Vector3d g = point.normalized();
        J_camera.rightCols(3) = -J.rightCols(3) * point * point.transpose();
        J_point.leftCols(2) =
            J.rightCols(3) * (Eigen::Matrix3d::Identity() - point * w.transpose()) * TangentBasis(g) / w.dot(g);
      } else if (point_dof == 2) {
        J_point.leftCols(2) = J.rightCols(3) * TangentBasis(point);
      } else {
        J_point = J.rightCols(3);
      }
      blocks.U.noalias() += J_camera.transpose() * J_camera;
      blocks.gradient_camera.noalias() -= J_camera.transpose() * r;
      PointBlock& block = blocks.points[j];
      block.V = J_point.transpose() * J_point;
      if (point_dof == 2) block.V(2, 2) = 1.0;
      block.W = J_camera.transpose() * J_point;
      block.gradient = -J_point.transpose() * r;
    }
    return blocks;
  }

  int PointDof() const { return model_ == TranslationModel::kUnitNorm ? 3 : 2; }

  // Rotation 3, translation tangent 2 (not for kZero), plane 3 (kPlanar).
  int CameraDof() const {
    switch (model_) {
      case TranslationModel::kZero:
        return 3;
      case TranslationModel::kUnitNorm:
        return 5;
      case TranslationModel::kPlanar:
        return 8;
    }
    return 5;
  }

  const TwoViewObservations& observations_;
  TranslationModel model_;
  mutable bool cached_ = false;
  mutable TwoViewState cached_state_;
  mutable NormalBlocks cached_blocks_;
};

struct PoseState {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

class PoseToModelProblem {
 public:
  PoseToModelProblem(const UnifiedCamera& camera, const std::vector<Eigen::Vector2d>& pixels,
                     const std::vector<Eigen::Vector3d>& model, const std::vector<int>& indices)
      : camera_(camera), pixels_(pixels), model_(model), indices_(indices) {}

  double Cost(const PoseState& state) const {
    double cost = 0.0;
    for (int j : indices_) {
      const auto pixel = camera_.Project(state.R * model_[j] + state.t);
      if (!pixel) return kInfinity;
      cost += (*pixel - pixels_[j]).squaredNorm();
    }
    return cost;
  }

  std::optional<Eigen::Matrix<double, 6, 1>> SolveStep(const PoseState& state, double damping) const {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (int j : indices_) {
      Eigen::Matrix<double, 2, 3> J_projection;
      const auto pixel = camera_.Project(state.R * model_[j] + state.t, &J_projection);
      if (!pixel) return std::nullopt;
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols(3) = -J_projection * state.R * Skew(model_[j]);  // R Exp(d) m ~ R m - R [m]x d
      J.rightCols(3) = J_projection;
      normal += J.transpose() * J;
      gradient -= J.transpose() * (*pixel - pixels_[j]);
    }
    Damp(&normal, damping);
    Eigen::Matrix<double, 6, 1> step = normal.ldlt().solve(gradient);
    if (!step.allFinite()) return std::nullopt;
    return step;
  }

  PoseState Apply(const PoseState& state, const Eigen::Matrix<double, 6, 1>& step) const {
    return {state.R * ExpSO3(step.head<3>()), state.t + step.tail<3>()};
  }
  double StepNorm(const Eigen::Matrix<double, 6, 1>& step) const { return step.norm(); }
  double StateNorm(const PoseState& state) const { return 1.0 + state.t.norm(); }

 private:
  const UnifiedCamera& camera_;
  const std::vector<Eigen::Vector2d>& pixels_;
  const std::vector<Eigen::Vector3d>& model_;
  const std::vector<int>& indices_;
};

RefinementSummary Summarize(const internal::LmReport& report) {
  return {report.iterations, report.initial_cost, report.final_cost};
}

}  // namespace

Eigen::Vector4d TwoViewResidual(const UnifiedCamera& camera, const Eigen::Matrix3d& R_initial_desired,
                                const Eigen::Vector3d& t_initial_desired, const Eigen::Vector3d& point_initial,
                                const Eigen::Vector2d& pixel_initial, const Eigen::Vector2d& pixel_desired) {
  const auto projected_initial = camera.Project(point_initial);
  const auto projected_desired = camera.Project(R_initial_desired.transpose() * (point_initial - t_initial_desired));
  if (!projected_initial || !projected_desired) return Eigen::Vector4d::Constant(kInfinity);
  Eigen::Vector4d residual;
  residual << *projected_initial - pixel_initial, *projected_desired - pixel_desired;
  return residual;
}

bool TwoViewResidualJacobian(const UnifiedCamera& camera, const Eigen::Matrix3d& R_initial_desired,
                             const Eigen::Vector3d& t_initial_desired, const Eigen::Vector3d& point_initial,
                             Eigen::Matrix<double, 4, 9>* jacobian) {
  const Eigen::Vector3d point_desired = R_initial_desired.transpose() * (point_initial - t_initial_desired);
  Eigen::Matrix<double, 2, 3> J_initial, J_desired;
  if (!camera.Project(point_initial, &J_initial) || !camera.Project(point_desired, &J_desired)) return false;
  jacobian->setZero();
  jacobian->block<2, 3>(0, 6) = J_initial;
  // R <- R Exp(delta) gives q <- Exp(-delta) q ~ q + [q]x delta.
  jacobian->block<2, 3>(2, 0) = J_desired * Skew(point_desired);
  jacobian->block<2, 3>(2, 3) = -J_desired * R_initial_desired.transpose();
  jacobian->block<2, 3>(2, 6) = J_desired * R_initial_desired.transpose();
  return true;
}

RefinementSummary RefineTwoView(const TwoViewObservations& observations, TranslationModel translation_model,
                                int max_iterations, TwoViewState* state, const internal::Deadline& deadline) {
  const TwoViewProblem problem(observations, translation_model);
  return Summarize(internal::MinimizeLevenbergMarquardt(problem, state, max_iterations, deadline));
}

RefinementSummary RefinePoseToModel(const UnifiedCamera& camera, const std::vector<Eigen::Vector2d>& pixels_initial,
                                    const std::vector<Eigen::Vector3d>& model_desired, const std::vector<int>& indices,
                                    int max_iterations, Eigen::Matrix3d* R_initial_desired,
                                    Eigen::Vector3d* t_initial_desired, const internal::Deadline& deadline) {
  const PoseToModelProblem problem(camera, pixels_initial, model_desired, indices);
  PoseState state{*R_initial_desired, *t_initial_desired};
  const internal::LmReport report = internal::MinimizeLevenbergMarquardt(problem, &state, max_iterations, deadline);
  *R_initial_desired = state.R;
  *t_initial_desired = state.t;
  return Summarize(report);
}

}  // namespace vsplan
