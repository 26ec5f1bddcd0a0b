// Starting values of the curve forms, the default reporting, and the form registry.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "fit/autodiff_residual.hpp"
#include "fit/curve_form.hpp"
#include "fit/forms/almen_laszlo_form.hpp"
#include "fit/forms/exp_tanh_form.hpp"
#include "fit/forms/polynomial_form.hpp"

namespace clutchopt::fit {

std::vector<ParameterSpec> CurveForm::ReportedParameters() const {
  std::vector<ParameterSpec> reported;
  for (const auto& spec : Parameters())
    if (!spec.fixed) reported.push_back(spec);
  return reported;
}

Eigen::VectorXd CurveForm::Report(const Eigen::VectorXd& internal) const {
  return ReportJacobian(internal) * internal;
}

Eigen::MatrixXd CurveForm::ReportJacobian(const Eigen::VectorXd&) const {
  const auto specs = Parameters();
  const auto reported = ReportedParameters();
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(reported.size()), static_cast<Eigen::Index>(specs.size()));
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (!specs[i].fixed) jacobian(row++, static_cast<Eigen::Index>(i)) = specs[i].internal_to_si;
  return jacobian;
}

std::vector<double> PolynomialForm::InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                                 const std::vector<double>& w) const {
  const auto n = static_cast<Eigen::Index>(x.size());
  const auto p = static_cast<Eigen::Index>(basis_.Size());
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sqrt_w = std::sqrt(w[static_cast<std::size_t>(i)]);
    double row[kMaxCurveParameters];
    basis_.Row(x[static_cast<std::size_t>(i)], row);
    for (Eigen::Index j = 0; j < p; ++j) a(i, j) = sqrt_w * row[j];
    b(i) = sqrt_w * y[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd solution = SolveLinearLeastSquares(a, b).solution;
  return std::vector<double>(solution.data(), solution.data() + solution.size());
}

std::vector<double> ExpTanhForm::InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                              const std::vector<double>& w) const {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return x[i] < x[j]; });
  const double y_max = *std::max_element(y.begin(), y.end());
  // Asymptote Fn ≈ a1 (lp − a2 − 1/a3) from the upper half of the curve (weighted line).
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (y[i] < 0.5 * y_max) continue;
    sw += w[i], sx += w[i] * x[i], sy += w[i] * y[i], sxx += w[i] * x[i] * x[i], sxy += w[i] * x[i] * y[i];
  }
  const double denominator = sw * sxx - sx * sx;
  double slope = denominator > 0 ? (sw * sxy - sx * sy) / denominator : 0.0;
  double intercept = sw > 0 ? (sy - slope * sx) / sw : 0.0;
  const double range = travel_max_mm_ - travel_min_mm_;
  if (!(slope > 0)) slope = std::max(y_max, 1.0) / range, intercept = 0.0;
  const double zero_crossing = -intercept / slope;  // a2 + 1/a3
  // Kiss point: the last travel before the force first exceeds 2 % of its maximum.
  double kiss = travel_min_mm_;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (y[order[k]] > 0.02 * y_max) {
      kiss = x[order[k == 0 ? 0 : k - 1]];
      break;
    }
  }
  const double gate = gate_gain_free_ ? std::min(gate_gain_per_mm_, 20.0 / range) : gate_gain_per_mm_;
  auto candidate = [&](double kiss_point) {
    double curvature = zero_crossing - kiss_point > 1e-3 * range ? 1.0 / (zero_crossing - kiss_point) : 10.0 / range;
    return std::vector<double>{std::clamp(slope, 2e-6, 5e6), kiss_point, std::clamp(curvature, 2e-3, 5e2), gate};
  };
  auto rss = [&](const std::vector<double>& p) {
    double sum = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * std::pow(y[i] - Evaluate(p.data(), x[i]), 2);
    return std::isfinite(sum) ? sum : kInfinity;
  };
  // The threshold guess, and kiss points on a grid up to the asymptote's zero crossing
  // (a3 = 1 / (crossing − kiss) keeps the asymptote): the lowest RSS starts the fit.
  std::vector<double> best = candidate(kiss);
  double best_rss = rss(best);
  const double top = std::clamp(zero_crossing, travel_min_mm_, travel_max_mm_);
  for (int j = 0; j < 40; ++j) {
    const std::vector<double> p = candidate(travel_min_mm_ + (top - travel_min_mm_) * j / 40.0);
    const double value = rss(p);
    if (value < best_rss) best = p, best_rss = value;
  }
  return best;
}

std::vector<double> AlmenLaszloForm::InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                                  const std::vector<double>& w) const {
  // Weighted cubic without intercept in SI travel, then the closed-form inversion of
  //   c1 = C t (t² + h²)/r²,  c2 = −1.5 C t h / r³,  c3 = 0.5 C t / r⁴.
  Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
  double scale = 0;
  for (double v : x) scale = std::max(scale, std::fabs(v) * 1e-3);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double sqrt_w = std::sqrt(w[i]), u = x[i] * 1e-3 / scale;
    for (int k = 0; k < 3; ++k) a(static_cast<Eigen::Index>(i), k) = sqrt_w * std::pow(u, k + 1);
    b(static_cast<Eigen::Index>(i)) = sqrt_w * y[i];
  }
  const Eigen::VectorXd c = SolveLinearLeastSquares(a, b).solution;
  const double c1 = c(0) / scale, c2 = c(1) / (scale * scale), c3 = c(2) / (scale * scale * scale);
  const double stiffness = geometry_.Stiffness();
  std::vector<double> guess = {2.0, 3.0, 2.0};  // t [mm], h0 [mm], r: a typical car diaphragm
  if (c3 > 0 && c1 > 0) {
    const double height_times_ratio = std::max(-c2 / (3.0 * c3), 0.0);  // h r [m]
    const double square = c1 / (2.0 * c3) - height_times_ratio * height_times_ratio;  // (r t)²
    if (square > 0) {
      const double thickness_times_ratio = std::sqrt(square);
      const double ratio = std::pow(thickness_times_ratio * stiffness / (2.0 * c3), 0.2);
      guess = {thickness_times_ratio / ratio * 1e3, std::max(height_times_ratio / ratio * 1e3, 0.1), ratio};
    }
  }
  const auto specs = Parameters();
  for (std::size_t i = 0; i < guess.size(); ++i) {
    const double margin = 1e-6 * (specs[i].upper - specs[i].lower);
    guess[i] = std::clamp(guess[i], specs[i].lower + margin, specs[i].upper - margin);
  }
  return guess;
}

std::map<std::string, double> AlmenLaszloForm::ModelDiaphragm(const Eigen::VectorXd& internal) const {
  const double t = internal(0) * 1e-3, h = internal(1) * 1e-3, r = internal(2);
  const double stiffness = geometry_.Stiffness();
  const double mm = 1e-3;  // c_k multiplies (lp / 1 mm)^k
  std::map<std::string, double> fields;
  for (int k = 0; k <= 10; ++k) fields["piston_force_c" + std::to_string(k)] = 0.0;
  fields["piston_force_c1"] = stiffness * t * (t * t + h * h) / (r * r) * mm;
  fields["piston_force_c2"] = -1.5 * stiffness * t * h / (r * r * r) * mm * mm;
  fields["piston_force_c3"] = 0.5 * stiffness * t / (r * r * r * r) * mm * mm * mm;
  return fields;
}

template class AutoDiffCurveForm<PolynomialForm>;
template class AutoDiffCurveForm<ExpTanhForm>;
template class AutoDiffCurveForm<AlmenLaszloForm>;

std::vector<std::string> CurveFormNames() { return {"poly", "exp-tanh", "almen-laszlo"}; }

std::unique_ptr<CurveForm> MakeCurveForm(const CurveFormOptions& options, const std::vector<double>& travel_mm) {
  if (travel_mm.empty()) throw std::invalid_argument("no data points");
  const auto [low, high] = std::minmax_element(travel_mm.begin(), travel_mm.end());
  return MakeCurveForm(options, *low, *high);
}

std::unique_ptr<CurveForm> MakeCurveForm(const CurveFormOptions& options, double travel_min_mm, double travel_max_mm) {
  if (options.form == "poly") {
    return std::make_unique<PolynomialForm>(PolynomialBasis::ForRange(travel_min_mm, travel_max_mm, options.degree, options.intercept));
  }
  if (options.form == "exp-tanh") {
    if (!(options.gate_gain_per_m > 0))
      throw std::invalid_argument("gate gain " + std::to_string(options.gate_gain_per_m) + " 1/m: expected > 0");
    return std::make_unique<ExpTanhForm>(travel_min_mm, travel_max_mm, options.gate_gain_free, options.gate_gain_per_m * 1e-3);
  }
  if (options.form == "almen-laszlo") {
    AlmenLaszloGeometry geometry{options.outer_diameter_m, options.inner_diameter_m, options.youngs_modulus_Pa,
                                 options.poissons_ratio};
    if (!(geometry.inner_diameter_m > 0 && geometry.outer_diameter_m > geometry.inner_diameter_m))
      throw std::invalid_argument("almen-laszlo: need outer diameter > inner diameter > 0");
    if (!(geometry.youngs_modulus_Pa > 0)) throw std::invalid_argument("almen-laszlo: Young's modulus must be > 0");
    if (!(geometry.poissons_ratio >= 0 && geometry.poissons_ratio < 0.5))
      throw std::invalid_argument("almen-laszlo: Poisson's ratio must be in [0, 0.5)");
    return std::make_unique<AlmenLaszloForm>(geometry);
  }
  throw std::invalid_argument("unknown curve form '" + options.form + "'; expected one of: poly, exp-tanh, almen-laszlo");
}

}  // namespace clutchopt::fit
