#include "studies/kinds/robust_section.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <boost/math/distributions/normal.hpp>

#include "studies/io/gnuplot_script.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

namespace {

constexpr int kMaxSamples = 2000;
constexpr int kMaxValidationSamples = 100000;

// The keys of a [[robust]] section, declared once (studies/io/setting_fields.hpp); the
// defaults are RobustSectionSpec's initialisers. [robust.sizing] is an [[optimize]] sizing
// table (its keys: the [[optimize]] field lists, studies/kinds/optimize_spec.cpp). The rules
// between keys (k_sd or failure_probability, a target's keys only with a target, seeds that
// differ, sample counts that can certify the target) stay in ReadRobustSpec.
constexpr auto kRobustFields = [](RobustSectionSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("k_sd_by_constraint", "table `{ CONSTRAINT = k_sd }`",
                                     "a k_sd in [0, 10] per named constraint of `sizing`, instead of the section's"));
  visit(by_section, BySectionSetting("nominal_constraints", "array of strings",
                                     "constraints of `sizing` held at the nominal parameters, as in Problem 1"));
  visit(by_section, BySectionSetting("sizing", "table",
                                     "the nominal Problem 1: an [[optimize]] sizing table (`sizing.` below)",
                                     Presence::required));
  VisitUncertainInputKeys(visit);
  // The failure probability, another way to give k_sd (not both): k_sd = Phi^-1(1 - p).
  // From 1e-12 (k_sd 7.03): below ~1e-16, 1 - p rounds to 1 and the quantile overflows, and
  // a normal tail that far out says nothing about a real actuator.
  visit(spec.failure_probability, SettingInfo{.key = "failure_probability",
                                              .lower = 1e-12,
                                              .upper = 0.5,
                                              .description = "a target: at most this failure probability per limit, "
                                                             "certified; instead of k_sd"});
  visit(spec.samples, SettingInfo{.key = "samples", .lower = 2, .upper = kMaxSamples, .description = "N, the fixed SAA sample set"});
  visit(spec.k_sd, SettingInfo{.key = "k_sd", .lower = 0.0, .upper = 10.0, .description = "each limit held at mean - k_sd sd; or failure_probability"});
  visit(spec.objective_k_sd, SettingInfo{.key = "objective_k_sd",
                                         .lower = 0.0,
                                         .upper = 10.0,
                                         .description = "the objective is mean + this sd of the peak"});
  visit(spec.validation_samples, SettingInfo{.key = "validation_samples",
                                             .lower = 10,
                                             .upper = kMaxValidationSamples,
                                             .description = "fresh samples assessing both optima (plain independent draws)"});
  visit(spec.validation_seed, SettingInfo{.key = "validation_seed",
                                          .lower = 0,
                                          .upper = 4294967295.0,
                                          .description = "their seed, other than `seed`"});
  // A target's keys (only with failure_probability). 0.9999: a certificate at 1 - 1e-4 needs
  // 10 / p fresh samples already; beyond that a run cannot afford the samples.
  visit(spec.confidence, SettingInfo{.key = "confidence",
                                     .lower = 0.5,
                                     .upper = 0.9999,
                                     .description = "with failure_probability: of the certificate (one-sided)"});
  visit(spec.calibration_samples, SettingInfo{.key = "calibration_samples",
                                              .lower = 100,
                                              .upper = kMaxValidationSamples,
                                              .description = "with failure_probability: samples that tune k_sd per limit"});
  visit(spec.calibration_seed, SettingInfo{.key = "calibration_seed",
                                           .lower = 0,
                                           .upper = 4294967295.0,
                                           .description = "with failure_probability: their seed, other than seed and "
                                                          "validation_seed"});
};

}  // namespace

FailureTarget TargetOf(const RobustSectionSpec& spec) {
  FailureTarget target;
  target.failure_probability = spec.failure_probability.value_or(0.5);
  target.confidence = spec.confidence;
  return target;
}

RobustSectionSpec ReadRobustSpec(const TomlContext& context) {
  RobustSectionSpec spec;
  ReadSettings(context, spec, kRobustFields);
  if (context.table.get("k_sd") && context.table.get("failure_probability"))
    throw InputError(context.Where(context.table.get("failure_probability")) + context.Field("failure_probability") +
                     ": give k_sd or failure_probability, not both");
  if (spec.failure_probability)
    spec.k_sd = boost::math::quantile(boost::math::normal_distribution<>(), 1.0 - *spec.failure_probability);
  else
    for (const char* key : {"confidence", "calibration_samples", "calibration_seed"})
      if (const toml::node* node = context.table.get(key))
        throw InputError(context.Where(node) + context.Field(key) + ": belongs to a failure target; give failure_probability " +
                         "(k_sd alone holds the limits by mean - k_sd sd, with no target to certify)");

  const toml::table* sizing = context.Table("sizing");
  if (!sizing)
    throw InputError(context.Where(nullptr) + context.Field("sizing") + ": missing; expected a table [" + context.path +
                     ".sizing] with the keys of an [[optimize]] sizing section");
  const TomlContext sizing_context{*sizing, context.file, context.Field("sizing")};
  spec.sizing = ReadOptimizeSpec(sizing_context);
  if (spec.sizing.problem != "sizing")
    throw InputError(sizing_context.Where(sizing->get("problem")) + sizing_context.Field("problem") +
                     ": only the quasi-static sizing problem has a robust form; allowed: sizing");

  if (const toml::table* by_name = context.Table("k_sd_by_constraint")) {
    const TomlContext c{*by_name, context.file, context.Field("k_sd_by_constraint")};
    for (const auto& [key, node] : *by_name) {
      const std::string name(key.str());
      const auto& constraints = spec.sizing.design.constraints;
      if (std::none_of(constraints.begin(), constraints.end(), [&](const QuasiStaticConstraintSpec& s) { return s.name == name; })) {
        std::vector<std::string> names;
        for (const auto& s : constraints) names.push_back(s.name);
        throw InputError(c.Where(&node) + c.Field(name) + ": no constraint of that name in " + sizing_context.path +
                         "; expected one of: " + JoinNames(names));
      }
      double k_sd = 0.0;
      setting_fields::Read(c, k_sd, SettingInfo{.key = name.c_str(), .lower = 0.0, .upper = 10.0});
      spec.k_sd_by_constraint[name] = k_sd;
    }
  }

  if (const toml::node* node = context.table.get("nominal_constraints")) {
    const toml::array* names = node->as_array();
    if (!names)
      throw InputError(context.Where(node) + context.Field("nominal_constraints") + ": expected an array of constraint names");
    for (const auto& element : *names) {
      const auto name = element.value<std::string>();
      const auto& constraints = spec.sizing.design.constraints;
      if (!name || std::none_of(constraints.begin(), constraints.end(), [&](const QuasiStaticConstraintSpec& s) { return s.name == *name; }))
        throw InputError(context.Where(&element) + context.Field("nominal_constraints") + ": " +
                         (name ? "'" + *name + "' is no constraint of " + sizing_context.path : std::string("expected a string")));
      if (spec.k_sd_by_constraint.count(*name))
        throw InputError(context.Where(&element) + context.Field("nominal_constraints") + ": '" + *name +
                         "' also has a k_sd_by_constraint entry; a nominal constraint has no k_sd");
      spec.nominal_constraints.push_back(*name);
    }
  }

  spec.inputs = ReadUncertainInputs(context);
  if (spec.inputs.Empty())
    throw InputError(context.Where(nullptr) + context.path + ": no uncertain inputs; give diaphragm_fit and/or tolerances");
  if (spec.validation_seed == spec.inputs.seed)
    throw InputError(context.Where(context.table.get("validation_seed")) + context.Field("validation_seed") +
                     ": equals seed; the fresh samples need another seed than the SAA sample set");
  if (spec.failure_probability) {
    // The three sample sets must be independent: a certificate on samples that also chose
    // the design would be biased towards passing.
    const auto where = [&](const char* key) { return context.Where(context.table.get(key)) + context.Field(key); };
    if (spec.calibration_seed == spec.inputs.seed || spec.calibration_seed == spec.validation_seed)
      throw InputError(where("calibration_seed") + ": " + std::to_string(spec.calibration_seed) +
                       " equals seed or validation_seed; the calibration samples need a seed of their own");
    const FailureTarget target = TargetOf(spec);
    const TargetThresholds t = ThresholdsOf(target, spec.calibration_samples, spec.validation_samples);
    if (t.most_certified_failures < 0)
      throw InputError(where("validation_samples") + ": " + std::to_string(spec.validation_samples) +
                       " fresh samples cannot certify failure_probability " + FormatNumber(*spec.failure_probability) +
                       " at confidence " + FormatNumber(spec.confidence) + " even with no failure; at least " +
                       std::to_string(LeastSamplesToShow(*spec.failure_probability, spec.confidence)) + " are needed");
    if (t.most_calibration_failures < 0)
      throw InputError(where("calibration_samples") + ": " + std::to_string(spec.calibration_samples) +
                       " calibration samples cannot show the aimed failure probability " + FormatNumber(t.aimed_probability) +
                       " at confidence " + FormatNumber(spec.confidence) + "; at least " +
                       std::to_string(LeastSamplesToShow(t.aimed_probability, spec.confidence)) + " are needed");
    RobustSizingSpec limits_of;
    limits_of.design = spec.sizing.design;
    limits_of.nominal_constraints = spec.nominal_constraints;
    limits_of.constraint_k_sd_by_name = spec.k_sd_by_constraint;
    if (TargetedLimits(limits_of, target).empty())
      throw InputError(where("failure_probability") + ": every limit is nominal or has its own k_sd; no limit to hold to it");
  }
  return spec;
}

std::vector<ActuatorParams<double>> DrawParameterSets(const UncertainInputs& inputs, std::uint64_t seed, int count,
                                                      const ActuatorParams<double>& base) {
  UncertainInputs seeded = inputs;
  seeded.seed = seed;
  std::vector<ActuatorParams<double>> sets;
  for (const auto& u : UnitPoints(seeded, count)) sets.push_back(ApplyUnitPoint<double>(seeded, base, u));
  return sets;
}

std::vector<SampleDeviation> DeviationsOf(const UncertainInputs& inputs, const QuasiStaticDesignSpec& design) {
  std::vector<SampleDeviation> deviation;
  for (const auto& v : design.variables) {
    SampleDeviation kind = SampleDeviation::additive;
    for (const auto& t : inputs.tolerances)
      if (t.target.parameter == v.parameter && t.relative) kind = SampleDeviation::relative;
    deviation.push_back(kind);
  }
  return deviation;
}

namespace {

// The robust problem's spec on the nominal problem's base (the study's parameters with the
// sizing's diaphragm): its SAA samples drawn, the deviations and the k_sd of the section.
RobustSizingSpec RobustSpecOf(const RobustSectionSpec& spec, const ActuatorParams<double>& base) {
  RobustSizingSpec robust;
  robust.design = spec.sizing.design;
  robust.samples = DrawParameterSets(spec.inputs, spec.inputs.seed, spec.samples, base);
  robust.deviation = DeviationsOf(spec.inputs, spec.sizing.design);
  robust.constraint_k_sd = spec.k_sd;
  robust.constraint_k_sd_by_name = spec.k_sd_by_constraint;
  robust.objective_k_sd = spec.objective_k_sd;
  robust.nominal_constraints = spec.nominal_constraints;
  return robust;
}

}  // namespace

RobustOutcome RunRobust(const RobustSectionSpec& spec, const ActuatorParams<double>& params, const std::string& where,
                        const UserDiaphragmValues& user_diaphragm) {
  const auto begin = std::chrono::steady_clock::now();
  RobustOutcome o;
  StatusLine(" nominal:");
  o.nominal = RunOptimize(spec.sizing, params, where, user_diaphragm);
  const ActuatorParams<double>& base = o.nominal.base;

  const RobustSizingSpec robust = RobustSpecOf(spec, base);
  for (const auto& u : UnitPoints(spec.inputs, spec.samples)) o.sample_values.push_back(SampleValues(spec.inputs, u, base));
  const std::unique_ptr<RobustSizingProblem> problem = BuildSectionProblem<RobustSizingProblem>(where, base, robust);
  // The robust problem starts where the nominal one does (the same start design).
  o.robust_start = o.nominal.start;
  problem->CompleteStart(o.robust_start);
  o.robust_start_assessment = Assess(*problem, o.robust_start, spec.sizing.options);
  o.robust_gradient_check = CheckGradients(*problem, o.robust_start);
  if (spec.failure_probability) {
    // κ per limit tuned on the calibration samples (a seed of their own), the design then
    // certified once on the fresh samples, which took no part in choosing it.
    const FailureTarget target = TargetOf(spec);
    o.targeted_limits = TargetedLimits(robust, target);
    const auto calibration = DrawParameterSets(spec.inputs, spec.calibration_seed, spec.calibration_samples, base);
    int step = 0;
    const RobustSolve solve = [&](const RobustSizingProblem& p) {
      StatusLine(" robust %d:", ++step);
      return RunSolvers(p, spec.sizing, o.robust_start);
    };
    try {
      o.calibration = CalibrateToTarget(base, robust, target, calibration, spec.validation_samples, solve);
    } catch (const std::invalid_argument& error) {
      throw InputError(where + error.what());
    }
    o.robust = o.calibration.results;
    // constraints.csv's start column: the start under the κ the reported optimum was solved with.
    RobustSizingSpec corrected = robust;
    corrected.constraint_k_sd_by_name = o.calibration.kappa_by_name;
    if (!corrected.constraint_k_sd_by_name.empty())
      o.robust_start_assessment = Assess(RobustSizingProblem(base, corrected), o.robust_start, spec.sizing.options);
    if (!o.calibration.met) o.requirements_not_met.push_back("calibration: " + o.calibration.reason);
  } else {
    StatusLine(" robust:");
    o.robust = RunSolvers(*problem, spec.sizing, o.robust_start);
  }
  const auto& best = o.robust.front();
  o.robust_figures = problem->nominal().Figures(problem->nominal().ParamsAt(best.x));

  // Plain independent draws: the Clopper-Pearson bound is exact for independent trials only
  // (a Latin hypercube's strata make the failures dependent).
  UncertainInputs independent = spec.inputs;
  independent.sampling = UncertainSampling::plain;
  const auto fresh = DrawParameterSets(independent, spec.validation_seed, spec.validation_samples, base);
  const auto& nominal_x = o.nominal.results.front().x;
  o.nominal_in_sample = AssessUnderUncertainty(base, robust.design, robust.deviation, nominal_x, robust.samples, spec.nominal_constraints);
  o.robust_in_sample = AssessUnderUncertainty(base, robust.design, robust.deviation, best.x, robust.samples, spec.nominal_constraints);
  o.nominal_fresh = AssessUnderUncertainty(base, robust.design, robust.deviation, nominal_x, fresh, spec.nominal_constraints);
  o.robust_fresh = AssessUnderUncertainty(base, robust.design, robust.deviation, best.x, fresh, spec.nominal_constraints);
  if (spec.failure_probability) {
    const FailureTarget target = TargetOf(spec);
    o.certificate = Certify(o.robust_fresh, o.targeted_limits, target);
    for (const auto& limit : o.certificate.limits)
      if (!limit.met)
        o.requirements_not_met.push_back(
            "limit '" + limit.estimate.name + "': " + std::to_string(limit.estimate.failures) + " of " +
            std::to_string(limit.estimate.samples) + " fresh samples fail; its upper bound " + FormatNumber(limit.estimate.upper_bound) +
            " at confidence " + FormatNumber(target.confidence) + " exceeds failure_probability " + FormatNumber(target.failure_probability));
  }
  o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return o;
}

// The sizing's targets within reach, then the nominal and the robust problems built as the run
// builds them: what they refuse is refused before the first case of the study (review of 27069c5).
void CheckRobustSection(const TomlContext& section, const ResolvedParameters& params) {
  const RobustSectionSpec spec = ReadRobustSpec(section);
  if (const toml::table* sizing = section.Table("sizing"))
    CheckTargetNormalForceReach(TomlContext{*sizing, section.file, section.Field("sizing")}, params, spec.sizing);
  const std::string where = section.Where(nullptr) + section.path + ": ";
  BuildSizingProblem(spec.sizing, params.params, where, UserDiaphragm(params));
  const ActuatorParams<double> base = SizingBase(spec.sizing, params.params, UserDiaphragm(params));
  BuildSectionProblem<RobustSizingProblem>(where, base, RobustSpecOf(spec, base));
}

namespace {

Json EstimateJson(const FailureEstimate& e) {
  return {{"name", e.name}, {"failures", e.failures}, {"samples", e.samples}, {"probability", e.probability},
          {"ci95_lower", e.lower95}, {"ci95_upper", e.upper95}};
}

Json AssessmentJson(const UncertaintyAssessment& a) {
  Json by = Json::array();
  for (const auto& e : a.by_constraint) by.push_back(EstimateJson(e));
  return {{"samples", a.any.samples},
          {"probability_of_failure_any_limit", EstimateJson(a.any)},
          {"probability_fail_safe_margin_negative", EstimateJson(a.fail_safe_negative)},
          {"by_constraint", by},
          {"peak_mean", a.peak_mean},
          {"peak_sd", a.peak_sd},
          {"peak_quantile95", a.peak_quantile95}};
}

Json TargetJson(const RobustSectionSpec& spec, const RobustOutcome& o) {
  const TargetCalibration& c = o.calibration;
  Json steps = Json::array();
  for (const auto& step : c.steps) {
    Json limits = Json::array();
    for (const auto& l : step.limits)
      limits.push_back({{"name", l.name}, {"k_sd", l.kappa}, {"calibration_failures", l.failures}, {"shortfall", l.shortfall},
                        {"spread", l.spread}, {"binding", l.binding}});
    steps.push_back({{"objective", step.objective}, {"feasible", step.feasible}, {"met", step.met}, {"status", step.status},
                     {"limits", limits}});
  }
  Json certificate = Json::array();
  for (const auto& l : o.certificate.limits) {
    Json e = EstimateJson(l.estimate);
    e["confidence"] = l.estimate.confidence;
    e["upper_bound"] = l.estimate.upper_bound;
    e["met"] = l.met;
    certificate.push_back(e);
  }
  Json kappa = Json::object();
  for (const auto& [name, k] : c.kappa_by_name) kappa[name] = k;
  return {{"failure_probability", *spec.failure_probability},
          {"confidence", spec.confidence},
          {"limits", o.targeted_limits},
          {"calibration_samples", spec.calibration_samples},
          {"calibration_seed", spec.calibration_seed},
          {"calibration_sampling", UncertainSamplingName(spec.inputs.sampling)},
          {"certification_samples", spec.validation_samples},
          {"certification_seed", spec.validation_seed},
          {"certification_sampling", "plain"},
          {"most_certified_failures", c.thresholds.most_certified_failures},
          {"aimed_probability", c.thresholds.aimed_probability},
          {"most_calibration_failures", c.thresholds.most_calibration_failures},
          {"calibration_met", c.met},
          {"calibration_converged", c.converged},
          {"calibration_reason", c.reason},
          {"chosen_step", c.chosen},
          {"k_sd_by_constraint", kappa},
          {"steps", steps},
          {"certificate", certificate},
          {"met", c.met && o.certificate.met}};
}

std::string EstimateText(const FailureEstimate& e) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.4g [%.4g, %.4g]", e.probability, e.lower95, e.upper95);
  return buffer;
}

}  // namespace

Json RunRobustSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                      const std::string& folder) {
  const RobustSectionSpec spec = ReadRobustSpec(section);
  const RobustOutcome o = RunRobust(spec, params.params, section.Where(nullptr) + section.path + ": ", UserDiaphragm(params));
  const std::string prefix = folder + "/";
  const OptimizationResult& nominal = o.nominal.results.front();
  const OptimizationResult& robust = o.robust.front();
  const std::string peak_unit = robust.objective_info.unit;
  std::vector<std::string> files = {prefix + "summary.json", prefix + "comparison.csv", prefix + "variables.csv",
                                    prefix + "constraints.csv", prefix + "samples.csv", prefix + "validation.csv"};

  // comparison.csv: one row per quantity, nominal optimum vs robust optimum.
  std::ostringstream table;
  table << "quantity,unit,nominal_optimum,robust_optimum\n";
  const auto row = [&](const std::string& quantity, const std::string& unit, double a, double b) {
    table << quantity << ',' << unit << ',' << FormatNumber(a) << ',' << FormatNumber(b) << '\n';
  };
  for (std::size_t j = 0; j < spec.sizing.design.variables.size(); ++j)
    row(nominal.variables[j].info.name, nominal.variables[j].info.unit, nominal.x[j], robust.x[j]);
  row("peak motor_torque_engaging at the nominal parameters", "Nm",
      o.nominal.after.peak_motor_torque_engaging_Nm, o.robust_figures.peak_motor_torque_engaging_Nm);
  row("min fail-safe margin at the nominal parameters", "N", o.nominal.after.min_fail_safe_margin_N,
      o.robust_figures.min_fail_safe_margin_N);
  row("peak mean over the fresh samples", peak_unit, o.nominal_fresh.peak_mean, o.robust_fresh.peak_mean);
  row("peak sd over the fresh samples", peak_unit, o.nominal_fresh.peak_sd, o.robust_fresh.peak_sd);
  row("peak 95 % quantile over the fresh samples", peak_unit, o.nominal_fresh.peak_quantile95, o.robust_fresh.peak_quantile95);
  const auto probability_rows = [&](const std::string& label, const FailureEstimate& a, const FailureEstimate& b) {
    row("P(" + label + ") fresh", "1", a.probability, b.probability);
    row("P(" + label + ") fresh ci95 lower", "1", a.lower95, b.lower95);
    row("P(" + label + ") fresh ci95 upper", "1", a.upper95, b.upper95);
  };
  probability_rows("any limit violated", o.nominal_fresh.any, o.robust_fresh.any);
  for (std::size_t c = 0; c < o.nominal_fresh.by_constraint.size(); ++c)
    probability_rows(o.nominal_fresh.by_constraint[c].name + " violated", o.nominal_fresh.by_constraint[c],
                     o.robust_fresh.by_constraint[c]);
  probability_rows("fail-safe margin < 0", o.nominal_fresh.fail_safe_negative, o.robust_fresh.fail_safe_negative);
  for (const auto& limit : o.certificate.limits) {
    const auto& name = limit.estimate.name;
    const auto at = std::find(o.nominal_fresh.constraint_names.begin(), o.nominal_fresh.constraint_names.end(), name) -
                    o.nominal_fresh.constraint_names.begin();
    const FailureEstimate& n = o.nominal_fresh.by_constraint[static_cast<std::size_t>(at)];
    row("P(" + name + " violated) fresh one-sided upper bound at confidence " + FormatNumber(spec.confidence), "1",
        EstimateFailure(name, n.failures, n.samples, spec.confidence).upper_bound, limit.estimate.upper_bound);
  }
  row("P(any limit violated) on the SAA samples", "1", o.nominal_in_sample.any.probability, o.robust_in_sample.any.probability);
  out.Write(prefix + "comparison.csv", table.str());

  WriteVariablesCsv(out, prefix, robust, o.robust_start);
  WriteConstraintsCsv(out, prefix, robust, o.robust_start_assessment);
  WriteConvergence(out, prefix, spec.title.empty() ? spec.name : spec.title, o.robust, o.robust_start_assessment.objective, files);

  // samples.csv: the SAA sample set (the values the robust problem averages over).
  std::ostringstream samples;
  samples << "sample";
  for (const auto& column : spec.inputs.Columns()) samples << ',' << column;
  samples << '\n';
  for (std::size_t s = 0; s < o.sample_values.size(); ++s) {
    samples << s;
    for (double v : o.sample_values[s]) samples << ',' << FormatNumber(v);
    samples << '\n';
  }
  out.Write(prefix + "samples.csv", samples.str());

  // calibration.csv: each κ step of a target, one row per limit.
  if (spec.failure_probability) {
    std::ostringstream steps;
    steps << "step,limit,k_sd,calibration_failures,calibration_samples,most_allowed_failures,shortfall,spread,binding,"
             "objective,feasible,met,status\n";
    for (std::size_t k = 0; k < o.calibration.steps.size(); ++k) {
      const CalibrationStep& step = o.calibration.steps[k];
      for (const auto& limit : step.limits)
        steps << k << ',' << limit.name << ',' << FormatNumber(limit.kappa) << ',' << limit.failures << ','
              << spec.calibration_samples << ',' << o.calibration.thresholds.most_calibration_failures << ','
              << FormatNumber(limit.shortfall) << ',' << FormatNumber(limit.spread) << ',' << (limit.binding ? 1 : 0) << ','
              << FormatNumber(step.objective) << ',' << (step.feasible ? 1 : 0) << ',' << (step.met ? 1 : 0) << ",\""
              << step.status << "\"\n";
    }
    out.Write(prefix + "calibration.csv", steps.str());
    files.push_back(prefix + "calibration.csv");
  }

  // validation.csv: every fresh sample at both optima, one block per design (gnuplot index 0, 1).
  std::ostringstream validation;
  const std::string peak_column = "peak_" + spec.sizing.design.objective.quantity;
  validation << "design,sample,min_fail_safe_margin_N," << peak_column;
  for (std::size_t c = 0; c < spec.sizing.design.constraints.size(); ++c) {
    const auto& cs = spec.sizing.design.constraints[c];
    validation << ",worst_" << cs.name << '_' << cs.quantity;  // the quantity's name carries its unit
  }
  validation << '\n';
  for (const auto* a : {&o.nominal_fresh, &o.robust_fresh}) {
    for (std::size_t s = 0; s < a->peak.size(); ++s) {
      validation << (a == &o.nominal_fresh ? "nominal" : "robust") << ',' << s << ',' << FormatNumber(a->min_fail_safe_margin_N[s])
                 << ',' << FormatNumber(a->peak[s]);
      for (double v : a->worst[s]) validation << ',' << FormatNumber(v);
      validation << '\n';
    }
    validation << "\n\n";
  }
  out.Write(prefix + "validation.csv", validation.str());

  // The empirical CDFs of the least fail-safe margin and of the peak, both designs.
  double fail_safe_bound = 0.0;
  for (const auto& cs : spec.sizing.design.constraints)
    if (cs.quantity == "fail_safe_margin_N") fail_safe_bound = cs.bound;
  const std::string m = std::to_string(spec.validation_samples);
  std::ostringstream plot;
  plot << "set multiplot layout 1,2 title " << GnuplotQuote("fresh samples (" + m + ", seed " + std::to_string(spec.validation_seed) + ")") << "\n"
       << "set grid\nset key bottom right\nset ylabel 'empirical CDF'\nset yrange [0:1]\n"
       << "set xlabel 'least fail-safe margin Fc - Fseq [N]'\n"
       << "set arrow 1 from " << FormatNumber(fail_safe_bound) << ",0 to " << FormatNumber(fail_safe_bound)
       << ",1 nohead dt 2 lc rgb 'red'\n"
       << "plot 'validation.csv' index 0 using 3:(1.0/" << m << ") smooth cumulative lw 2 title 'nominal optimum', "
       << "'validation.csv' index 1 using 3:(1.0/" << m << ") smooth cumulative lw 2 title 'robust optimum'\n"
       << "unset arrow 1\nset xlabel " << GnuplotQuote("peak |" + spec.sizing.design.objective.quantity + "| [" + peak_unit + "]") << " noenhanced\n"
       << "plot 'validation.csv' index 0 using 4:(1.0/" << m << ") smooth cumulative lw 2 title 'nominal optimum', "
       << "'validation.csv' index 1 using 4:(1.0/" << m << ") smooth cumulative lw 2 title 'robust optimum'\n"
       << "unset multiplot\n";
  out.Write(prefix + "validation.gp", "# Fresh-sample empirical CDFs, nominal vs robust optimum. Data: validation.csv.\n"
                                      "set datafile separator ','\nset key noenhanced\n" +
                                          GnuplotPngAndSvg("validation", plot.str(), 1100, 500));
  out.RunGnuplot(prefix + "validation.gp");
  for (const char* f : {"validation.gp", "validation.png", "validation.svg"}) files.push_back(prefix + f);

  Json nominal_results = Json::array(), robust_results = Json::array();
  for (const auto& r : o.nominal.results) nominal_results.push_back(ResultToJson(r, ConstraintDetail::active_or_violated));
  for (const auto& r : o.robust) robust_results.push_back(ResultToJson(r, ConstraintDetail::active_or_violated));
  Json by_name = Json::object();
  for (const auto& [name, kappa] : spec.k_sd_by_constraint) by_name[name] = kappa;
  const double price = o.robust_figures.peak_motor_torque_engaging_Nm - o.nominal.after.peak_motor_torque_engaging_Nm;
  Json summary = {
      {"kind", "robust"},
      {"name", spec.name},
      {"title", spec.title},
      {"clutchopt_version", kVersion},
      {"formulation", "mean - k_sd sd of every constraint row over the SAA samples; objective: peak over the travel of "
                      "mean + objective_k_sd sd of |q| (epigraph)"},
      {"samples", spec.samples},
      {"k_sd", spec.k_sd},
      {"k_sd_by_constraint", by_name},
      {"nominal_constraints", spec.nominal_constraints},
      {"objective_k_sd", spec.objective_k_sd},
      {"uncertain_inputs", UncertainInputsJson(spec.inputs)},
      {"validation_samples", spec.validation_samples},
      {"validation_seed", spec.validation_seed},
      {"nominal_status", nominal.status},
      {"robust_status", robust.status},
      {"feasible", nominal.feasible && robust.feasible},
      {"robust_objective", robust.objective},
      {"nominal_peak_at_nominal_parameters", o.nominal.after.peak_motor_torque_engaging_Nm},
      {"robust_peak_at_nominal_parameters", o.robust_figures.peak_motor_torque_engaging_Nm},
      {"price_in_peak", price},
      {"price_in_peak_percent", 100.0 * price / o.nominal.after.peak_motor_torque_engaging_Nm},
      {"nominal_fresh", AssessmentJson(o.nominal_fresh)},
      {"robust_fresh", AssessmentJson(o.robust_fresh)},
      {"nominal_in_sample", AssessmentJson(o.nominal_in_sample)},
      {"robust_in_sample", AssessmentJson(o.robust_in_sample)},
      {"nominal_figures", FiguresToJson(o.nominal.after)},
      {"robust_figures", FiguresToJson(o.robust_figures)},
      {"robust_gradient_check_at_start", {{"derivatives_checked", o.robust_gradient_check.derivatives_checked},
                                          {"max_error", o.robust_gradient_check.max_error},
                                          {"passed", o.robust_gradient_check.passed}}},
      {"nominal_results", nominal_results},
      {"robust_results", robust_results},
      {"wall_time_s", o.wall_time_s},
      {"parameters", ParametersToJson(params)},
      {"files", files}};
  if (spec.failure_probability) {
    summary["formulation"] = "mean - k_sd sd of every constraint row over the SAA samples, k_sd corrected per limit on the "
                             "calibration samples; the limits certified on the fresh samples (one-sided Clopper-Pearson); "
                             "objective: peak over the travel of mean + objective_k_sd sd of |q| (epigraph)";
    summary["target"] = TargetJson(spec, o);
  }
  summary["requirements_not_met"] = o.requirements_not_met;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  StatusLine("\nclutchopt: %s: P(any limit violated) on %d fresh samples: nominal %s, robust %s; peak %.6g -> %.6g %s\n",
             spec.name.c_str(), spec.validation_samples, EstimateText(o.nominal_fresh.any).c_str(),
             EstimateText(o.robust_fresh.any).c_str(), o.nominal.after.peak_motor_torque_engaging_Nm,
             o.robust_figures.peak_motor_torque_engaging_Nm, peak_unit.c_str());
  for (const auto& limit : o.certificate.limits)
    StatusLine("clutchopt: %s: %s: %d of %d fresh samples fail, %.4g [95 %%: %.4g, %.4g]; upper bound %.4g at confidence %g: %s %g\n",
               spec.name.c_str(), limit.estimate.name.c_str(), limit.estimate.failures, limit.estimate.samples,
               limit.estimate.probability, limit.estimate.lower95, limit.estimate.upper95, limit.estimate.upper_bound,
               spec.confidence, limit.met ? "within" : "NOT within", *spec.failure_probability);
  return summary;
}

SectionWork EstimateRobustWork(const RobustSectionSpec& spec) {
  const double travel = static_cast<double>(spec.sizing.design.travel_points);
  const SectionWork nominal = SolveWork(spec.sizing, travel);
  const double solves = spec.failure_probability ? static_cast<double>(TargetOf(spec).iterations) : 1.0;
  const SectionWork robust = SolveWork(spec.sizing, static_cast<double>(spec.samples) * travel);
  const double calibration = spec.failure_probability ? solves * static_cast<double>(spec.calibration_samples) : 0.0;
  const double assessed = travel * (2.0 * spec.samples + 2.0 * spec.validation_samples + calibration);
  return {nominal.model_evaluations + solves * robust.model_evaluations + assessed,
          "nominal " + FormatWorkCount(nominal.model_evaluations) + " + " + FormatWorkCount(solves) + " robust solve(s) x " +
              robust.detail + " (" + FormatWorkCount(spec.samples) + " samples x " + FormatWorkCount(travel) +
              " travel points) + " + FormatWorkCount(assessed) + " for the assessments"};
}

namespace {

std::vector<KeyRow> RobustKeyRows() {
  std::vector<KeyRow> rows = KeyRows<RobustSectionSpec>(kRobustFields);
  const std::vector<KeyRow> sizing = SizingKeyRows("sizing.");
  rows.insert(rows.end(), sizing.begin(), sizing.end());
  return rows;
}

}  // namespace

StudySectionKind RobustSectionKind() {
  return SingleRunKind{.check = CheckRobustSection,
                       .run = RunRobustSection,
                       .keys = RobustKeyRows,
                       .estimate = EstimateOfSpec<ReadRobustSpec, EstimateRobustWork>};
}

}  // namespace clutchopt
