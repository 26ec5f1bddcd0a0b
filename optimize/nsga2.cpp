#include "optimize/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <pagmo/utils/genetic_operators.hpp>
#include <pagmo/utils/multi_objective.hpp>

namespace clutchopt::optimize {

Nsga2::Nsga2(std::vector<double> lower, std::vector<double> upper, Nsga2Options options)
    : lower_(std::move(lower)), upper_(std::move(upper)), options_(options),
      random_(static_cast<std::mt19937::result_type>(options.seed)) {
  if (lower_.empty() || lower_.size() != upper_.size()) throw std::invalid_argument("NSGA-II: bounds of the design variables expected");
  for (std::size_t j = 0; j < lower_.size(); ++j)
    if (!std::isfinite(lower_[j]) || !std::isfinite(upper_[j]) || !(lower_[j] < upper_[j]))
      throw std::invalid_argument("NSGA-II: variable " + std::to_string(j + 1) + " needs finite bounds, lower < upper");
  if (options_.population < 8 || options_.population % 4 != 0)
    throw std::invalid_argument("NSGA-II: population must be a multiple of 4, at least 8");
  if (options_.generations < 0) throw std::invalid_argument("NSGA-II: generations must be >= 0");
  if (options_.mutation_probability < 0.0) options_.mutation_probability = 1.0 / static_cast<double>(lower_.size());
}

std::vector<std::vector<double>> Nsga2::Ask() {
  if (pending_ || rounds_ >= TotalRounds()) return {};
  const auto n = static_cast<std::size_t>(options_.population);
  asked_.clear();
  if (rounds_ == 0) {
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> x(lower_.size());
      for (std::size_t j = 0; j < x.size(); ++j) {
        std::uniform_real_distribution<double> uniform(lower_[j], upper_[j]);
        x[j] = uniform(random_);
      }
      asked_.push_back(std::move(x));
    }
  } else {
    std::vector<std::size_t> shuffle1(n), shuffle2(n);
    std::iota(shuffle1.begin(), shuffle1.end(), std::size_t{0});
    std::iota(shuffle2.begin(), shuffle2.end(), std::size_t{0});
    std::shuffle(shuffle1.begin(), shuffle1.end(), random_);
    std::shuffle(shuffle2.begin(), shuffle2.end(), random_);
    const std::pair<pagmo::vector_double, pagmo::vector_double> bounds{lower_, upper_};
    for (std::size_t i = 0; i < n; i += 4)
      for (const auto* shuffle : {&shuffle1, &shuffle2}) {
        const std::size_t p1 = Tournament((*shuffle)[i], (*shuffle)[i + 1]);
        const std::size_t p2 = Tournament((*shuffle)[i + 2], (*shuffle)[i + 3]);
        auto children = pagmo::sbx_crossover(x_[p1], x_[p2], bounds, 0, options_.crossover_probability,
                                             options_.crossover_distribution, random_);
        pagmo::polynomial_mutation(children.first, bounds, 0, options_.mutation_probability, options_.mutation_distribution, random_);
        pagmo::polynomial_mutation(children.second, bounds, 0, options_.mutation_probability, options_.mutation_distribution, random_);
        asked_.push_back(std::move(children.first));
        asked_.push_back(std::move(children.second));
      }
  }
  ++rounds_;
  pending_ = true;
  return asked_;
}

void Nsga2::Tell(const std::vector<Nsga2Fitness>& fitness) {
  if (!pending_ || fitness.size() != asked_.size()) throw std::invalid_argument("NSGA-II: fitnesses do not match the round asked");
  pending_ = false;
  std::vector<std::vector<double>> x = x_;
  std::vector<Nsga2Fitness> f = fitness_;
  x.insert(x.end(), asked_.begin(), asked_.end());
  f.insert(f.end(), fitness.begin(), fitness.end());
  const auto keep = SelectBest(f, static_cast<std::size_t>(options_.population), nullptr, nullptr);
  x_.clear();
  fitness_.clear();
  for (std::size_t i : keep) {
    x_.push_back(x[i]);
    fitness_.push_back(f[i]);
  }
  SelectBest(fitness_, fitness_.size(), &rank_, &crowding_);
}

std::vector<std::size_t> Nsga2::SelectBest(const std::vector<Nsga2Fitness>& fitness, std::size_t count,
                                           std::vector<double>* ranks, std::vector<double>* crowding) const {
  const std::size_t size = fitness.size();
  std::vector<double> rank(size, 0.0), distance(size, 0.0);
  std::vector<std::size_t> feasible, infeasible;
  for (std::size_t i = 0; i < size; ++i) (fitness[i].feasible ? feasible : infeasible).push_back(i);
  double fronts = 0.0;
  if (feasible.size() == 1) {
    distance[feasible[0]] = std::numeric_limits<double>::infinity();
    fronts = 1.0;
  } else if (feasible.size() >= 2) {
    std::vector<pagmo::vector_double> points;
    for (std::size_t i : feasible) points.push_back(fitness[i].objectives);
    const auto sorted = pagmo::fast_non_dominated_sorting(points);
    const auto& front_list = std::get<0>(sorted);
    fronts = static_cast<double>(front_list.size());
    for (std::size_t r = 0; r < front_list.size(); ++r) {
      const auto& members = front_list[r];
      for (auto member : members) rank[feasible[member]] = static_cast<double>(r);
      if (members.size() <= 2) {
        for (auto member : members) distance[feasible[member]] = std::numeric_limits<double>::infinity();
        continue;
      }
      std::vector<pagmo::vector_double> front;
      for (auto member : members) front.push_back(points[member]);
      const auto cd = pagmo::crowding_distance(front);
      for (std::size_t q = 0; q < members.size(); ++q) distance[feasible[members[q]]] = cd[q];
    }
  }
  // Infeasible designs after every feasible front, by total violation (equal violations share a rank).
  std::stable_sort(infeasible.begin(), infeasible.end(),
                   [&](std::size_t a, std::size_t b) { return fitness[a].violation < fitness[b].violation; });
  double next = fronts;
  for (std::size_t q = 0; q < infeasible.size(); ++q) {
    if (q > 0 && fitness[infeasible[q]].violation > fitness[infeasible[q - 1]].violation) next += 1.0;
    rank[infeasible[q]] = next;
  }
  std::vector<std::size_t> order(size);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (rank[a] != rank[b]) return rank[a] < rank[b];
    return distance[a] > distance[b];
  });
  order.resize(std::min(count, size));
  if (ranks) *ranks = rank;
  if (crowding) *crowding = distance;
  return order;
}

std::size_t Nsga2::Tournament(std::size_t a, std::size_t b) {
  if (rank_[a] < rank_[b]) return a;
  if (rank_[b] < rank_[a]) return b;
  if (crowding_[a] > crowding_[b]) return a;
  if (crowding_[b] > crowding_[a]) return b;
  return std::uniform_real_distribution<double>(0.0, 1.0)(random_) < 0.5 ? a : b;
}

Nsga2Fitness FitnessOf(const MultiObjectiveProblem& problem, const EvaluatedDesign& design) {
  Nsga2Fitness fitness;
  fitness.feasible = design.evaluated && design.feasible;
  fitness.violation = design.evaluated ? design.violation : std::numeric_limits<double>::infinity();
  if (design.evaluated) fitness.objectives = MinimizationForm(problem, design.objectives);
  return fitness;
}

std::vector<EvaluatedDesign> RunNsga2(const MultiObjectiveProblem& problem, const Nsga2Options& options,
                                      double feasibility_tolerance) {
  std::vector<double> lower, upper;
  for (const auto& v : problem.Variables()) {
    lower.push_back(v.lower);
    upper.push_back(v.upper);
  }
  Nsga2 loop(lower, upper, options);
  std::vector<EvaluatedDesign> all;
  for (auto designs = loop.Ask(); !designs.empty(); designs = loop.Ask()) {
    std::vector<Nsga2Fitness> fitness;
    for (const auto& x : designs) {
      all.push_back(EvaluateDesign(problem, x, feasibility_tolerance));
      fitness.push_back(FitnessOf(problem, all.back()));
    }
    loop.Tell(fitness);
  }
  return all;
}

}  // namespace clutchopt::optimize
