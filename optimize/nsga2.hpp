// NSGA-II (Deb et al. 2002) with constrained domination, as an ask/tell loop whose
// generations the study engine evaluates as rounds of cases.
//
// Generation loop (as pagmo 2.18's nsga2::evolve): shuffle the population twice; from each
// quadruple of a shuffle take two binary-tournament winners, cross them by simulated binary
// crossover (SBX, distribution index η_c, probability p_c) and mutate both children by
// polynomial mutation (η_m, probability p_m per variable); the N children and the N parents
// are ranked together and the best N survive.
//
// Ranking (Deb 2000's constrained domination, the feasibility rule): a feasible design beats
// an infeasible one; of two infeasible designs the one of smaller total scaled violation
// Σ max(0, c_i) wins; feasible designs are ranked by non-dominated sorting, ties within a
// front broken by crowding distance (larger first).
//
// Why not pagmo's own nsga2 with pagmo::unconstrain: nsga2 refuses constrained problems, and
// unconstrain turns the constraints into a penalty (death, kuri, weighted, ignore_c,
// ignore_o) whose weights shift the front or, for "death", give every infeasible design the
// same worst fitness, so a population that starts infeasible (the shipped problems' random
// designs mostly are) has nothing to climb. The feasibility rule needs no weight and never
// ranks an infeasible design above a feasible one. And nsga2::evolve evaluates inside its
// loop, while here every generation is a round of cases on the engine (threads, MPI ranks,
// resume). So the loop is ours, and its operators, sorting and crowding are pagmo's
// (sbx_crossover, polynomial_mutation, fast_non_dominated_sorting, crowding_distance).
//
// Deterministic: one std::mt19937 seeded with `seed`; the same seed and the same fitnesses
// give the same generations, whatever evaluates them and in which order.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "optimize/multi_objective.hpp"

namespace clutchopt::optimize {

struct Nsga2Options {
  int population = 40;                  ///< N, a multiple of 4, ≥ 8
  int generations = 50;                 ///< offspring generations after the initial population
  double crossover_probability = 0.95;  ///< p_c, [0, 1]
  double crossover_distribution = 10.0; ///< η_c, [1, 100]
  double mutation_probability = -1.0;   ///< p_m per variable, [0, 1]; < 0: 1/n
  double mutation_distribution = 50.0;  ///< η_m, [1, 100]
  std::uint64_t seed = 1;
};

/// What the loop needs of an evaluated design.
struct Nsga2Fitness {
  std::vector<double> objectives;  ///< minimisation form (multi_objective.hpp); ignored when infeasible
  double violation = 0.0;          ///< Σ max(0, scaled violation); ∞ for a failed evaluation
  bool feasible = false;
};

class Nsga2 {
 public:
  /// Bounds of the design variables [their units]; throws std::invalid_argument for bad options.
  Nsga2(std::vector<double> lower, std::vector<double> upper, Nsga2Options options);

  /// The designs of the next round: the initial population (generation 0), then each
  /// generation's offspring; empty when every generation has been told.
  std::vector<std::vector<double>> Ask();
  /// Their fitnesses, in Ask order.
  void Tell(const std::vector<Nsga2Fitness>& fitness);

  /// Generations asked so far (0 before the first Ask).
  int rounds_asked() const { return rounds_; }
  /// Rounds in all: 1 + options.generations.
  int TotalRounds() const { return 1 + options_.generations; }
  const std::vector<std::vector<double>>& population() const { return x_; }
  const std::vector<Nsga2Fitness>& population_fitness() const { return fitness_; }

 private:
  std::vector<std::size_t> SelectBest(const std::vector<Nsga2Fitness>& fitness, std::size_t count,
                                      std::vector<double>* ranks, std::vector<double>* crowding) const;
  std::size_t Tournament(std::size_t a, std::size_t b);
  std::vector<double> lower_, upper_;
  Nsga2Options options_;
  std::mt19937 random_;
  std::vector<std::vector<double>> x_;       ///< current population
  std::vector<Nsga2Fitness> fitness_;
  std::vector<double> rank_, crowding_;      ///< of the current population
  std::vector<std::vector<double>> asked_;   ///< designs of the pending round
  int rounds_ = 0;
  bool pending_ = false;
};

/// The fitness of an evaluated design of a multi-objective problem.
Nsga2Fitness FitnessOf(const MultiObjectiveProblem& problem, const EvaluatedDesign& design);

/// The whole loop serially (tests, benchmarks): every design evaluated, in evaluation order
/// (round by round); the study runs the loop on the engine.
std::vector<EvaluatedDesign> RunNsga2(const MultiObjectiveProblem& problem, const Nsga2Options& options,
                                      double feasibility_tolerance);

}  // namespace clutchopt::optimize
