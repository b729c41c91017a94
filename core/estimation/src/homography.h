#pragma once
// The homography of a plane between the views, on bearings:
// f_initial ~ H f_desired, H = R + t n^T / d for the plane n^T p_desired = d
// (Chesi 2009 §3.3; Malis & Vargas 2007).

#include <Eigen/Core>
#include <vector>

#include "two_view_geometry.h"

namespace vsplan {

// Normalized DLT (Hartley & Zisserman Alg. 4.2) on `indices` (>= 4). The
// result is scaled so that its middle singular value is 1 and the points map
// to their own rays (f_initial . H f_desired > 0 for most of them).
std::vector<Eigen::Matrix3d> DltHomography(const std::vector<BearingPair>& pairs, const std::vector<int>& indices,
                                           const Eigen::Matrix3d& conditioning_initial,
                                           const Eigen::Matrix3d& conditioning_desired);

// Exactly four correspondences: true when the one homography through them
// (the DLT's constraint f_initial x H f_desired = 0 does not see the sign of
// a ray) maps some desired ray onto the antipode of its initial ray. A plane
// in front of both cameras maps every ray onto its own (depth ratios are
// positive), so then no such plane passes through the four: noise on a wide
// lens or a mismatch, and four points leave nothing to tell which.
bool FourPointHomographyFlipsARay(const std::vector<BearingPair>& pairs);

// Symmetric transfer error as a distance in the joint image space (pixels):
// half the root sum of squares of the angular transfer errors in the two
// views, each times its px/rad scale.
double HomographyTransferErrorPx(const Eigen::Matrix3d& H, const Eigen::Matrix3d& H_inverse, const BearingPair& pair);

// The homography through `indices` (>= 4) at the local minimum, from
// H_start, of the sum of the squared transfer errors of both views, each in
// pixels (the symmetric transfer error of Hartley & Zisserman §4.2.2 on
// bearings; the sine of each angular error, which is the angle to third
// order), by Levenberg–Marquardt; scaled as DltHomography's. H_start must
// keep every ray on its side (the sine cannot tell a ray from its
// antipode). The DLT
// minimizes an algebraic error instead, a poor stand-in on few points in
// groups: seven points in groups of five and two leave one 12–30 px off the
// DLT through all of them and off every four-point sample's, where the
// refined homography explains each within the noise.
Eigen::Matrix3d RefineHomographyTransfer(const std::vector<BearingPair>& pairs, const std::vector<int>& indices,
                                         const Eigen::Matrix3d& H_start);

struct PlanarPose {
  RelativePose pose;               // |t| = 1 (or 0 for no translation)
  Eigen::Vector3d normal_desired;  // unit plane normal, desired frame
};

// The up to four decompositions of a calibrated homography (Malis–Vargas,
// through OpenCV's decomposeHomographyMat with K = I).
std::vector<PlanarPose> DecomposeHomography(const Eigen::Matrix3d& H);

}  // namespace vsplan
