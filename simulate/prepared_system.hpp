// What an integrator evaluates many times at the same parameters — a System's Derivative,
// Outputs and KinematicOutputs — with the quantities derived from those parameters
// computed once at the start instead of at every call. A System that has such quantities
// gives Prepare() (ForceAidedSystem: tan αb of the screw); PrepareSystem returns it, or,
// for any other System, a view that calls the System itself. Either refers to the System
// it came from: valid while that lives, unchanged (an integrator holds both for one run).
#pragma once

#include <utility>

namespace clutchopt {

/// A System without derived quantities, seen through the interface of a prepared one.
template <class System>
struct UnpreparedSystem {
  const System* system;
  // S = System keeps each requirement dependent: checked where called, so a System without
  // KinematicOutputs (ExistingSystem) lacks only that member here too.
  template <class S = System, class... Arguments>
    requires requires(const S& s, Arguments&&... arguments) { s.Derivative(std::forward<Arguments>(arguments)...); }
  void Derivative(Arguments&&... arguments) const {
    system->Derivative(std::forward<Arguments>(arguments)...);
  }
  template <class S = System, class... Arguments>
    requires requires(const S& s, Arguments&&... arguments) { s.Outputs(std::forward<Arguments>(arguments)...); }
  auto Outputs(Arguments&&... arguments) const {
    return system->Outputs(std::forward<Arguments>(arguments)...);
  }
  template <class S = System, class... Arguments>
    requires requires(const S& s, Arguments&&... arguments) { s.KinematicOutputs(std::forward<Arguments>(arguments)...); }
  auto KinematicOutputs(Arguments&&... arguments) const {
    return system->KinematicOutputs(std::forward<Arguments>(arguments)...);
  }
};

/// system.Prepare() when the System has it, else UnpreparedSystem.
template <class System>
auto PrepareSystem(const System& system) {
  if constexpr (requires { system.Prepare(); })
    return system.Prepare();
  else
    return UnpreparedSystem<System>{&system};
}

}  // namespace clutchopt
