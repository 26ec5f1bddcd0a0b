// Force-travel data made from a known law, for the fit's tests and benchmarks: `points`
// travels evenly from 0 to travel_max_m, each force the law at that travel [N] plus what
// `noise` adds for point i, on the loading branch, CSV lines from 2 (after the header).
#pragma once

#include <string>
#include <utility>

#include "fit/force_travel_data.hpp"

namespace clutchopt::fit {

/// law(travel_m) → force [N]; noise(i) → added force [N]; weight(i) → relative weight [1].
template <class Law, class Noise, class Weight>
ForceTravelData SyntheticForceTravel(std::string file, int points, double travel_max_m, Law&& law, Noise&& noise,
                                     Weight&& weight) {
  ForceTravelData data;
  data.file = std::move(file);
  data.force_column = "force_N";
  for (int i = 0; i < points; ++i) {
    const double travel_m = travel_max_m * i / (points - 1);
    data.travel_m.push_back(travel_m);
    data.force_N.push_back(law(travel_m) + noise(i));
    data.weight.push_back(weight(i));
    data.branch.push_back(Branch::kLoading);
    data.line.push_back(i + 2);
  }
  return data;
}

}  // namespace clutchopt::fit
