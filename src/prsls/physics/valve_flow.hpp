#pragma once
/// @file
/// The valve as an orifice: the tank's gas flows through the valve's passage into the
/// cylinder behind the piston, so the cylinder's pressure lags the tank's while the piston
/// moves, where the report (and the pressure ramp of valve_opening.hpp) puts the whole
/// tank's pressure on the piston at once. SI units.
///
/// Two control volumes of one ideal gas (specific gas constant R, ratio of specific heats k):
///  - the tank, V_t fixed, expanding as p·ρ^−n = const (n the scenario's process exponent:
///    k adiabatic, 1 isothermal, or the polytropic one): p_t = p_t0·(m_t/m_t0)^n,
///    T_t = T0·(m_t/m_t0)^(n−1);
///  - the cylinder, V_c = V_dead + A·y, whose pressure follows from its energy balance with the
///    gas entering at the upstream stagnation temperature:
///        dp_c/dt = (n/V_c)·(R·T_in·ṁ − p_c·dV_c/dt)
///    (exact for adiabatic filling, n = k; with n = 1 the cylinder stays at the inflow's
///    temperature; polytropic n interpolates between them, an approximation).
/// The mass flow through the valve is isentropic nozzle flow with a discharge coefficient:
///        ṁ = Cd·A_v(t)·√(p_up·ρ_up)·Ψ(p_down/p_up),
///        Ψ = √(2k/(k−1)·(r^(2/k) − r^((k+1)/k)))   subsonic,
///        Ψ = √(k·(2/(k+1))^((k+1)/(k−1)))           choked (r below (2/(k+1))^(k/(k−1))),
/// from the higher pressure to the lower (back into the tank if the piston compresses the
/// cylinder). Within 0.5 % of equal pressures (r above kLinearFrom) Ψ is taken linear in
/// 1 − r, continuous with the law: the law's slope is infinite there, which held an implicit
/// integrator to microsecond steps for as long as the pressures stayed equal. The passage opens as A_v(t) = A_full·r(t), r the smooth step of
/// valve_opening.hpp over the opening time (fully open at once when that is zero).
/// At valve opening the cylinder holds the dead volume's air at ambient pressure and T0.
///
/// The state is (tank mass, cylinder mass, cylinder pressure). With a large passage and no
/// dead volume the two pressures stay equal and the whole charge expands as the report's gas
/// law on V_t + A·y (tested).

#include "prsls/scenario/scenario.hpp"
#include "prsls/physics/valve_opening.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// Ψ(r) of the isentropic nozzle for r = p_down/p_up in (0, 1] and ratio of specific heats k:
/// choked below the critical ratio, subsonic above it, and linear in 1 − r within 0.5 % of equal
/// pressures (ValveFlow::kLinearFrom), continuous with the law there.
double isentropicFlowFunction(double pressureRatio, double specificHeatRatio);

struct GasCharge {
  double tankMass = 0;           ///< kg
  double cylinderMass = 0;       ///< kg
  double cylinderPressure = 0;   ///< Pa, absolute
};

class ValveFlow {
public:
  static constexpr double kLinearFrom = 0.995;

  ValveFlow(const Scenario& scenario);

  GasCharge initialCharge() const;
  /// d/dt of the charge at time t (s), piston displacement y (m) and velocity ẏ (m/s).
  GasCharge rates(const GasCharge& charge, double time, double pistonDisplacement, double pistonVelocity) const;
  /// Mass flow from tank to cylinder, kg/s (negative back into the tank).
  double massFlow(const GasCharge& charge, double time, double pistonDisplacement) const;

  double tankPressure(const GasCharge& charge) const;
  /// Net force on the piston, N, positive in retraction.
  double force(const GasCharge& charge) const { return pistonArea_ * (charge.cylinderPressure - ambientPressure_); }
  /// The cylinder's gas temperature over T0.
  double cylinderTemperatureRatio(const GasCharge& charge, double pistonDisplacement) const;
  double cylinderVolume(double pistonDisplacement) const { return deadVolume_ + pistonArea_ * pistonDisplacement; }
  double pistonArea() const { return pistonArea_; }
  double ambientPressure() const { return ambientPressure_; }

private:
  /// Ψ(r) of the isentropic nozzle, r = p_down/p_up in (0, 1].
  double flowFunction(double pressureRatio) const;

  double tankVolume_, deadVolume_, pistonArea_, ambientPressure_;
  double initialTankPressure_, initialTemperature_, gasConstant_;
  double initialTankMass_;
  double exponent_;           // n of the process
  double specificHeatRatio_;  // k of the nozzle
  double fullArea_;           // Cd·A_full, m²
  ValveOpening opening_;
};

}  // namespace prsls

PRSLS_PUBLIC_END
