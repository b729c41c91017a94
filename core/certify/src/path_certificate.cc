#include "vsplan/core/certify/path_certificate.h"

#include "vsplan/core/base/result.h"

namespace vsplan {

std::optional<ConstraintMinimum> PathCertificate::SmallestOfKind(ConstraintKind kind) const {
  std::optional<ConstraintMinimum> smallest;
  for (const ConstraintMinimum& m : minima) {
    if (m.atom.kind == kind &&
        (!smallest || m.lower_bound - m.atom.required < smallest->lower_bound - smallest->atom.required))
      smallest = m;
  }
  return smallest;
}

PathCertificate CertifyAtoms(const std::vector<ConstraintAtom>& atoms, const std::vector<AtomMinimum>& minima) {
  VSPLAN_CHECK(atoms.size() == minima.size());
  PathCertificate certificate;
  certificate.certified = true;
  for (size_t i = 0; i < atoms.size(); ++i) {
    certificate.minima.push_back({atoms[i], minima[i].value, minima[i].w, minima[i].lower_bound});
    const ConstraintMinimum& m = certificate.minima.back();
    certificate.certified = certificate.certified && m.satisfied();
    if (certificate.binding < 0 || m.slack() < certificate.minima[certificate.binding].slack())
      certificate.binding = static_cast<int>(i);
  }
  return certificate;
}

PathCertificate CertifyPath(const CameraPath& path, const PlanningScene& scene,
                            const std::vector<ConstraintAtom>& atoms) {
  return CertifyAtoms(atoms, AtomMinima(path, scene, atoms));
}

}  // namespace vsplan
