#pragma once
/// @file
/// The three-mass system's part in a run's rows, shared by every engine: the run's header, the
/// columns that follow from the motion (gas state, drag, retraction) and the energy ledger's
/// closed-form terms. SI units.

#include <string>

#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"

namespace prsls {

/// An empty run of `scenario` on `engine` in `formulation`: the header every engine fills.
RunResult beginRun(const Scenario& scenario, const ThreeMassSystem& system, const std::string& engine,
                   Formulation formulation);

/// Fills the columns that follow from the motion alone: the gas state at piston displacement
/// `gasAt` (the analytic scheme evaluates it at its station, the others at the motion's own),
/// the parachute's drag and the retraction with its rates.
void fillMotionColumns(const ThreeMassSystem& system, double gasAt, Station& station);
/// The same with the gas state at the piston's displacement already known (a locked piston's).
void fillMotionColumns(const ThreeMassSystem& system, const GasState& gas, Station& station);

/// A vertical wind's work is the run's first extension channel, "wind" (ThreeMassSystem::windPower),
/// present only in moving air: still-air runs keep the report's columns.
constexpr std::size_t kWindChannel = 0;
/// Sets `station`'s wind work, J, when the air moves (nothing in still air).
void setWindWork(const ThreeMassSystem& system, double windWork, Station& station);
/// The wind's work at `station`, J (0 in still air).
double windWorkOf(const ThreeMassSystem& system, const Station& station);
/// The air's work from `from` to `to`, `dt` apart, by the trapezoidal rule on the powers at
/// their canopy velocities (second order, like the linear-acceleration scheme): the drag's and a
/// vertical wind's.
void addAirWorkOverStep(const ThreeMassSystem& system, const Station& from, double dt, Station& to);

/// Fills the ledger columns of `station` from its motion: kinetic energy, gravity and friction
/// work from the system, the residual from those and the gas and drag work already set.
void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station);
/// The same with the station's kinetic energy given (the canopy's air at its altitude).
void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station, double kineticEnergy);

}  // namespace prsls
