// Almen-László disc-spring law (DIN EN 16983 / DIN 2092) with the diaphragm finger lever:
//   F(s) = 4E / (1 − ν²) · t⁴ / (K1 De²) · (s/t) [ (h0/t − s/t)(h0/t − s/(2t)) + 1 ]
//   K1 = (1/π) ((δ − 1)/δ)² / ((δ + 1)/(δ − 1) − 2 / ln δ),  δ = De / Di
// s disc deflection from the free cone, t thickness, h0 free cone height, De/Di outer and
// inner (finger root) diameters, E Young's modulus, ν Poisson's ratio. The fingers are a
// lever of ratio r between the disc and the release point: travel lp = r s, release
// force Fc = F / r. The curve falls over part of its travel when h0/t > √2.
// Free: t, h0, r (bounded to physical ranges); fixed: De, Di, E, ν.
// Note: expanded in lp this is exactly a cubic without intercept,
//   Fc = C (t³ + t h0²)/r² lp − 1.5 C t h0 / r³ lp² + 0.5 C t / r⁴ lp³,  C = 4E/((1−ν²) K1 De²),
// which gives the starting values; ModelDiaphragm() hands the model those coefficients.
#pragma once

#include <cmath>
#include <numbers>

#include "fit/autodiff_curve_form.hpp"

namespace clutchopt::fit {

struct AlmenLaszloGeometry {
  double outer_diameter_m = 0.200;   ///< De [m]
  double inner_diameter_m = 0.150;   ///< Di [m], De > Di > 0
  double youngs_modulus_Pa = 206e9;  ///< E [Pa]
  double poissons_ratio = 0.3;       ///< ν [1], in [0, 0.5)

  /// K1 [1], DIN shape factor.
  double ShapeFactor() const {
    const double delta = outer_diameter_m / inner_diameter_m;
    return (1.0 / std::numbers::pi) * std::pow((delta - 1.0) / delta, 2) / ((delta + 1.0) / (delta - 1.0) - 2.0 / std::log(delta));
  }
  /// C = 4E / ((1 − ν²) K1 De²) [N/m⁴].
  double Stiffness() const {
    return 4.0 * youngs_modulus_Pa / ((1.0 - poissons_ratio * poissons_ratio) * ShapeFactor() * outer_diameter_m * outer_diameter_m);
  }
};

/// Release force Fc [N] at release travel lp [m] of a disc spring of thickness t [m],
/// free cone height h0 [m] and finger lever ratio r [1].
template <class T>
T AlmenLaszloReleaseForce(const AlmenLaszloGeometry& geometry, const T& thickness, const T& cone_height,
                          const T& lever_ratio, const T& travel) {
  const T s = travel / lever_ratio;
  const T t = thickness;
  const T h = cone_height;
  const T disc_force = T(geometry.Stiffness()) * (s * t * t * t + s * t * (h - s) * (h - T(0.5) * s));
  return disc_force / lever_ratio;
}

class AlmenLaszloForm : public AutoDiffCurveForm<AlmenLaszloForm> {
 public:
  explicit AlmenLaszloForm(AlmenLaszloGeometry geometry) : geometry_(geometry) {}

  /// p = {t [mm], h0 [mm], r [1]}.
  template <class T>
  T Evaluate(const T* p, double travel_mm) const {
    return AlmenLaszloReleaseForce(geometry_, p[0] * T(1e-3), p[1] * T(1e-3), p[2], T(travel_mm * 1e-3));
  }

  std::string Name() const override { return "almen-laszlo"; }
  std::string Description() const override { return "Almen-Laszlo disc spring with finger lever"; }
  std::size_t ParameterCount() const override { return 3; }
  std::vector<ParameterSpec> Parameters() const override {
    return {{"thickness", "m", "disc thickness t", 1e-3, 0.2, 10.0},
            {"cone_height", "m", "free cone height h0", 1e-3, 0.05, 20.0},
            {"lever_ratio", "1", "finger lever ratio r (release travel / disc deflection)", 1.0, 0.5, 20.0}};
  }
  std::vector<double> InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                   const std::vector<double>& w) const override;
  std::vector<FixedQuantity> FixedQuantities() const override {
    return {{"outer_diameter", "m", "disc outer diameter De", geometry_.outer_diameter_m},
            {"inner_diameter", "m", "disc inner (finger root) diameter Di", geometry_.inner_diameter_m},
            {"youngs_modulus", "Pa", "Young's modulus E", geometry_.youngs_modulus_Pa},
            {"poissons_ratio", "1", "Poisson's ratio", geometry_.poissons_ratio}};
  }
  std::map<std::string, double> ModelDiaphragm(const Eigen::VectorXd& internal) const override;
  const AlmenLaszloGeometry& geometry() const { return geometry_; }

 private:
  AlmenLaszloGeometry geometry_;
};

extern template class AutoDiffCurveForm<AlmenLaszloForm>;  // instantiated in curve_forms.cpp

}  // namespace clutchopt::fit
