// Exponential/tanh normal-force law, eq. (16):
//   Fn = a1 [ x − (1 − exp(−a3 x)) / a3 ] · (0.5 tanh(g x) + 0.5),  x = lp − a2
// a1 asymptotic stiffness, a2 kiss point, a3 > 0 curvature, g gate gain (fixed at the
// paper's 100 /mm or free). Internal units: mm, N/mm, 1/mm; reported in SI. A free gate
// starts soft, at min(given gain, 20 / data range): from a sharp gate its gradient vanishes.
// The product exp(−a3 x) · gate is evaluated in the form that cannot overflow below the
// kiss point: for x < 0, exp(−a3 x)(0.5 tanh(g x) + 0.5) = exp((2g − a3) x) / (1 + exp(2 g x)),
// the same function (an identity, not an approximation), so both branches share value
// and derivatives. When a3 > 2g that term grows without bound below the kiss point (the law
// itself does); its exponent is capped at kExponentCap = 80 so that a trial step of the
// solver there gives a huge finite residual (~1e35 N), which Ceres rejects, instead of
// inf. The cap changes nothing where |Fn| < ~1e30 N.
#pragma once

#include <algorithm>
#include <cmath>

#include "fit/autodiff_curve_form.hpp"

namespace clutchopt::fit {

class ExpTanhForm : public AutoDiffCurveForm<ExpTanhForm> {
 public:
  static constexpr double kExponentCap = 80.0;

  ExpTanhForm(double travel_min_mm, double travel_max_mm, bool gate_gain_free, double gate_gain_per_mm)
      : travel_min_mm_(travel_min_mm), travel_max_mm_(travel_max_mm), gate_gain_free_(gate_gain_free),
        gate_gain_per_mm_(gate_gain_per_mm) {}

  template <class T>
  T Evaluate(const T* p, double travel_mm) const {
    using std::exp;
    using std::tanh;
    const T& a1 = p[0];
    const T& a2 = p[1];
    const T& a3 = p[2];
    const T& g = p[3];
    const T x = T(travel_mm) - a2;
    const T gate = T(0.5) * tanh(g * x) + T(0.5);
    T exponent = x >= T(0.0) ? -a3 * x : (T(2.0) * g - a3) * x;
    if (exponent > T(kExponentCap)) exponent = T(kExponentCap);
    const T decaying_gate = x >= T(0.0) ? exp(exponent) * gate : exp(exponent) / (T(1.0) + exp(T(2.0) * g * x));
    return a1 * (x * gate - (gate - decaying_gate) / a3);
  }

  // The fit's hot loop: value and gradient in closed form (the Jets cost ~4 × the value).
  // With t = tanh(g x), G = (1 + t) / 2, E = exp(exponent), D = the decaying gate, h = G − D:
  //   f = a1 (x G − h / a3),  ∂f/∂a1 = x G − h / a3,  ∂f/∂a2 = −∂f/∂x,
  //   ∂f/∂x = a1 (G + x G_x − (G_x − D_x) / a3),  ∂f/∂a3 = a1 (D_a3 / a3 + h / a3²),
  //   ∂f/∂g = a1 (x G_g − (G_g − D_g) / a3),  G_x = g (1 − t²) / 2,  G_g = x (1 − t²) / 2;
  //   x >= 0: D = E G, E = exp(−a3 x);  x < 0: D = E / (1 + Q), E = exp((2g − a3) x),
  //   Q = exp(2 g x); a capped exponent has no derivative (as in Evaluate's Jets).
  void ForcesAndJacobian(const double* p, const double* travel_mm, std::size_t n, double* force, double* jacobian) const override {
    if (!jacobian) {
      for (std::size_t i = 0; i < n; ++i) force[i] = Evaluate(p, travel_mm[i]);
      return;
    }
    const double a1 = p[0], a2 = p[1], a3 = p[2], g = p[3];
    for (std::size_t i = 0; i < n; ++i) {
      const double x = travel_mm[i] - a2;
      const double t = std::tanh(g * x);
      const double gate = 0.5 * t + 0.5;
      const double sech2 = 1.0 - t * t;
      const double gate_x = 0.5 * g * sech2, gate_g = 0.5 * x * sech2;
      double decaying, decaying_x, decaying_a3, decaying_g;
      if (x >= 0.0) {
        double exponent = -a3 * x;
        const bool capped = exponent > kExponentCap;
        if (capped) exponent = kExponentCap;
        const double e = std::exp(exponent);
        const double e_x = capped ? 0.0 : -a3 * e, e_a3 = capped ? 0.0 : -x * e;
        decaying = e * gate;
        decaying_x = e_x * gate + e * gate_x;
        decaying_a3 = e_a3 * gate;
        decaying_g = e * gate_g;
      } else {
        double exponent = (2.0 * g - a3) * x;
        const bool capped = exponent > kExponentCap;
        if (capped) exponent = kExponentCap;
        const double e = std::exp(exponent), q = std::exp(2.0 * g * x), denominator = 1.0 + q;
        const double e_x = capped ? 0.0 : (2.0 * g - a3) * e, e_a3 = capped ? 0.0 : -x * e, e_g = capped ? 0.0 : 2.0 * x * e;
        decaying = e / denominator;
        decaying_x = e_x / denominator - e * (2.0 * g * q) / (denominator * denominator);
        decaying_a3 = e_a3 / denominator;
        decaying_g = e_g / denominator - e * (2.0 * x * q) / (denominator * denominator);
      }
      const double h = gate - decaying;
      const double shape = x * gate - h / a3;
      force[i] = a1 * shape;
      double* row = jacobian + 4 * i;
      row[0] = shape;
      row[1] = -a1 * (gate + x * gate_x - (gate_x - decaying_x) / a3);
      row[2] = a1 * (decaying_a3 / a3 + h / (a3 * a3));
      row[3] = a1 * (x * gate_g - (gate_g - decaying_g) / a3);
    }
  }
  std::size_t ParameterCount() const override { return 4; }
  std::string Name() const override { return "exp-tanh"; }
  std::string Description() const override {
    return std::string("exp-tanh normal force, eq. (16), gate gain ") + (gate_gain_free_ ? "free" : "fixed");
  }
  std::vector<ParameterSpec> Parameters() const override {
    const double range = travel_max_mm_ - travel_min_mm_;
    return {{"a1", "N/m", "asymptotic stiffness (normal_force_stiffness)", 1e3, 1e-6, 1e7},
            {"a2", "m", "kiss point (kiss_point)", 1e-3, travel_min_mm_ - range, travel_max_mm_},
            {"a3", "1/m", "curvature of the approach to a1 (normal_force_curvature)", 1e3, 1e-3, 1e3},
            {"gate_gain", "1/m", "tanh gate gain at the kiss point", 1e3, 1e-1, 1e4, !gate_gain_free_}};
  }
  std::vector<double> InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                   const std::vector<double>& w) const override;
  std::map<std::string, double> ModelDiaphragm(const Eigen::VectorXd& internal) const override {
    return {{"normal_force_stiffness", internal(0) * 1e3},
            {"kiss_point", internal(1) * 1e-3},
            {"normal_force_curvature", internal(2) * 1e3},
            {"gate_gain", internal(3) * 1e3}};
  }
  double gate_gain_per_mm() const { return gate_gain_per_mm_; }

 private:
  double travel_min_mm_, travel_max_mm_;
  bool gate_gain_free_;
  double gate_gain_per_mm_;
};

extern template class AutoDiffCurveForm<ExpTanhForm>;  // instantiated in curve_forms.cpp

}  // namespace clutchopt::fit
