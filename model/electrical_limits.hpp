// Electrical limits of the actuator drive (Liu et al. 2017, "Controller design": the
// current loop saturates at ±8 A, the 12 V supply bounds the voltage).
#pragma once

#include "model/field_info.hpp"

namespace clutchopt {

template <class T>
struct ElectricalLimits {
  /// i_max, motor current limit (symmetric) [A], (0, 1000].
  T current_limit{8.0};
  /// V_s, supply voltage (symmetric limit of the applied voltage) [V], (0, 1000].
  T supply_voltage{12.0};
};

template <class T, class Visitor>
void VisitFields(ElectricalLimits<T>& p, Visitor&& visit) {
  visit(p.current_limit, FieldInfo{"current_limit", "i_max", "A", 1e-6, 1000.0, "motor current limit (+/-)"});
  visit(p.supply_voltage, FieldInfo{"supply_voltage", "V_s", "V", 1e-6, 1000.0, "supply voltage (+/- limit)"});
}

}  // namespace clutchopt
