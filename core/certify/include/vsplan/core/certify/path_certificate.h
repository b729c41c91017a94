#pragma once
// The certificate of a plan, independent of the planner that made it: for
// every constraint atom (constraint_atoms.h) a certified lower bound of its
// minimum over the continuous interval w in [0, 1], the smallest value found
// and where. A plan is certified only if every lower bound meets its
// requirement, and every depth lower bound is > 0 (in front of the camera,
// strictly, even when no minimum depth is asked).
//
// Thread-safety: pure functions; safe to call concurrently.

#include <optional>
#include <vector>

#include "vsplan/core/certify/constraint_atoms.h"

namespace vsplan {

struct ConstraintMinimum {
  ConstraintAtom atom;
  double value = 0.0;        // the smallest g(w) found, the atom's unit
  double w = 0.0;            // where it is reached
  double lower_bound = 0.0;  // certified: min over w of g(w) >= lower_bound (-inf: none)
  // The certified normalized slack (lower_bound - required) / reference.
  double slack() const { return NormalizedSlack(atom, lower_bound); }
  bool satisfied() const {
    return lower_bound >= atom.required && (atom.kind != ConstraintKind::kDepth || lower_bound > 0.0);
  }
};

struct PathCertificate {
  std::vector<ConstraintMinimum> minima;  // one per atom, BuildConstraintAtoms order
  bool certified = false;                 // every minimum >= its requirement
  // The atom with the smallest normalized slack (the binding constraint);
  // -1 when there are no atoms.
  int binding = -1;
  // The minimum of a kind with the smallest certified slack, or nullopt when
  // the kind has no atom.
  std::optional<ConstraintMinimum> SmallestOfKind(ConstraintKind kind) const;
  double smallest_slack() const { return binding < 0 ? 0.0 : minima[binding].slack(); }
};

PathCertificate CertifyAtoms(const std::vector<ConstraintAtom>& atoms, const std::vector<AtomMinimum>& minima);
PathCertificate CertifyPath(const CameraPath& path, const PlanningScene& scene,
                            const std::vector<ConstraintAtom>& atoms);

}  // namespace vsplan
