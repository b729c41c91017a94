#pragma once
// The essential matrix on bearings: f_initial^T E f_desired = 0 with
// E = [t_initial_desired]x R_initial_desired (Chesi 2009 §3.3; Shen–Chesi §3.2
// run the eight-point algorithm on the points lifted to the virtual plane —
// bearings are the same rays, and also serve rays beyond 90 degrees).

#include <Eigen/Core>
#include <array>
#include <vector>

#include "two_view_geometry.h"

namespace vsplan {

// Eight-point algorithm (Longuet-Higgins 1981) with Hartley conditioning on
// the correspondences `indices` (>= 8), then the projection onto the essential
// manifold (singular values (s, s, 0)). Returns nothing when the data is rank
// deficient beyond repair.
std::vector<Eigen::Matrix3d> EightPointEssential(const std::vector<BearingPair>& pairs, const std::vector<int>& indices,
                                                 const Eigen::Matrix3d& conditioning_initial,
                                                 const Eigen::Matrix3d& conditioning_desired);

// OpenCV's five-point RANSAC (Nister 2004, cv::findEssentialMat; its RNG is
// seeded with a constant, so the answer is deterministic) on the virtual-plane
// points of the pairs whose rays have z > 0. The five-point solver is far
// less sensitive to noise than the eight-point one on weak geometry (few
// points, a narrow target); its hypotheses join ours and the scores decide.
// The threshold is converted to the virtual plane at the mean px/rad scale;
// at most max_iterations samples are drawn.
std::vector<Eigen::Matrix3d> FivePointEssentialOpenCv(const std::vector<BearingPair>& pairs, double threshold_px,
                                                      int max_iterations);

// First-order geometric (Sampson) distance of one correspondence to E, in
// pixels: the epipolar residual divided by its gradient with respect to
// tangent displacements of both bearings, each weighted by its px/rad scale.
double EssentialSampsonErrorPx(const Eigen::Matrix3d& E, const BearingPair& pair);

// The four (R, t) with E ~ [t]x R, |t| = 1 (Hartley & Zisserman Result 9.19).
std::array<RelativePose, 4> DecomposeEssential(const Eigen::Matrix3d& E);

}  // namespace vsplan
