#pragma once
// The certificate of a plan, independent of the planner that made it (issue 3
// §4): for every constraint atom (constraint_atoms.h) its exact minimum over
// the continuous interval w in [0, 1] and where it is reached. A plan is
// certified only if every minimum is at least its requirement.
//
// Thread-safety: pure functions; safe to call concurrently.

#include <optional>
#include <vector>

#include "vsplan/core/constraint_atoms.h"

namespace vsplan {

struct ConstraintMinimum {
  ConstraintAtom atom;
  double value = 0.0;  // min over w of g(w), the atom's unit
  double w = 0.0;      // where it is reached
  double slack() const { return NormalizedSlack(atom, value); }
  bool satisfied() const { return value >= atom.required; }
};

struct PathCertificate {
  std::vector<ConstraintMinimum> minima;  // one per atom, BuildConstraintAtoms order
  bool certified = false;                 // every minimum >= its requirement
  // The atom with the smallest normalized slack (the binding constraint);
  // -1 when there are no atoms.
  int binding = -1;
  // The smallest minimum of a kind (over its atoms), or nullopt when the
  // kind has no atom.
  std::optional<ConstraintMinimum> SmallestOfKind(ConstraintKind kind) const;
  double smallest_slack() const { return binding < 0 ? 0.0 : minima[binding].slack(); }
};

PathCertificate CertifyAtoms(const std::vector<ConstraintAtom>& atoms, const std::vector<PathMargin>& minima);
PathCertificate CertifyPath(const CameraPath& path, const PlanningScene& scene,
                            const std::vector<ConstraintAtom>& atoms);

}  // namespace vsplan
