#pragma once
// Each constraint atom (constraint_atoms.h) compared with a level lambda, as
// a surd polynomial f (surd_positivity.h) with
//   g(w) >= lambda for every w in [0, 1]   iff   f(w) >= 0 for every w,
// built in interval arithmetic from the path's own coefficients, so that a
// proof about f is one about the atom of the double inputs. With
// c = E(r)^T (h - t) (camera_path.h), S = |c|^2, D = c_z + xi sqrt(S),
// N_u = fx c_x + skew c_y, N_v = fy c_y and the Chesi (28) correction
// L(w) = (1 - w) a + w b per axis:
//   depth      c_z / |r|^2 >= lambda    iff  c_z - lambda |r|^2 >= 0      (|r|^2 > 0);
//   image      s (c0 + L + N / D) + beta >= lambda
//                                        iff  s N + M D >= 0, M = s (c0 + L) + beta - lambda
//              (c0 = cx or cy, s = +1 for the left and top sides, -1 with
//              beta = width - 1 or height - 1 for the others; D > 0), i.e.
//              A = s N + M c_z and B = xi M;
//   dead zone  |(N_u + L_u D, N_v + L_v D)| / D >= lambda > 0
//                                        iff  sum (N + L D)^2 - lambda^2 D^2 >= 0  (D > 0),
//              expanded with sqrt(S)^2 = S;
//   obstacle   |t - center| >= lambda > 0  iff  |t - center|^2 - lambda^2 >= 0;
//   workspace  n^T t - offset >= lambda (a polynomial).
// These are conditions on the real lens: Shen–Chesi's mapping of the image
// bounds to the virtual plane (30) is exact only at the corner where it is
// evaluated, so it is not used. The image and dead-zone equivalences need D > 0, which a certified depth
// c_z > 0 gives for every xi >= 0; the depth one needs |r|^2 > 0
// (EulerNormSquared, to be proven strictly positive).

#include <array>
#include <optional>
#include <vector>

#include "interval_polynomial.h"
#include "surd_positivity.h"
#include "vsplan/core/certify/constraint_atoms.h"
#include "vsplan/core/path/camera_path.h"
#include "vsplan/core/scene/planning_scene.h"

namespace vsplan {

class AtomPolynomials {
 public:
  AtomPolynomials(const CameraPath& path, const PlanningScene& scene);

  // f as above; nullopt when g >= lambda holds trivially (a distance
  // compared with lambda <= 0).
  std::optional<SurdPolynomial> AtLevel(const ConstraintAtom& atom, double level);

  // |r(w)|^2, whose strict positivity the depth equivalence needs.
  const IntervalPolynomial& EulerNormSquared() const { return euler_norm_squared_; }

 private:
  struct Feature {
    std::array<IntervalPolynomial, 3> c;
    IntervalPolynomial S;
  };
  const Feature& FeatureOf(int index);
  SurdPolynomial Image(const ConstraintAtom& atom, const Feature& f, double level) const;
  SurdPolynomial DeadZone(const ConstraintAtom& atom, const Feature& f, double level) const;
  IntervalPolynomial Correction(int feature, int axis) const;

  const PlanningScene& scene_;
  std::array<IntervalPolynomial, 3> t_;
  std::array<IntervalPolynomial, 9> E_;  // E(r(w)) of Chesi (18), row-major
  IntervalPolynomial euler_norm_squared_;
  std::vector<std::optional<Feature>> features_;
};

}  // namespace vsplan
