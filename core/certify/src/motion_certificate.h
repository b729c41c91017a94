#pragma once
// The certificate of a PBVS sampled motion (sampled_motion.h) between its
// samples: branch and bound over each step with rigorous derivative bounds
// (motion_certificate.cc).

#include <vector>

#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/certify/path_certificate.h"
#include "vsplan/core/path/sampled_motion.h"

namespace vsplan {

// The certificate of a sampled motion over the whole of [0, N Ts]: for each
// atom, a rigorous lower bound of its minimum over the exact motion, within
// 1e-6 of the atom's reference of the true minimum, or the smallest sampled
// value when that is below the requirement (then it is a real violation);
// w = time / (N Ts). Image and dead-zone atoms need a pinhole camera
// (checked); where a feature is not projectable they take -reference.
PathCertificate CertifySampledMotion(const SampledMotion& motion, const PlanningScene& scene,
                                     const std::vector<ConstraintAtom>& atoms);

}  // namespace vsplan
