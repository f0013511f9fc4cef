#pragma once
/// @file
/// Simbody force elements of the retractor, one physical idea each. Each reports the power
/// it delivers to the system, which the WorkMeter integrates into the energy ledger.
/// SI units; Simbody's Ground frame is URDF's (z up).

#include <Simbody.h>

#include <memory>
#include <cstdint>
#include <optional>
#include <vector>

#include "prsls/physics/gas_law.hpp"
#include "prsls/physics/parachute.hpp"
#include "prsls/physics/retractor_friction.hpp"
#include "prsls/physics/valve_flow.hpp"
#include "prsls/physics/valve_opening.hpp"
#include "prsls/multibody/slider_form.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::environment {
class WindField;
class AirColumn;
}  // namespace prsls::environment

namespace prsls::multibody {

/// Anything that can say how much power it puts into the system in a state.
class PowerSource {
public:
  virtual ~PowerSource() = default;
  /// W; the state is realized to Velocity.
  virtual double calcPower(const SimTK::State& state) const = 0;
  /// dP/dt, W/s; the state is realized to Acceleration. Lets the dense output interpolate the
  /// work to fifth order between integrator steps.
  virtual double calcPowerRate(const SimTK::State& state) const = 0;
};

/// One part of an element's power as a PowerSource of its own: an element that is both elastic
/// and dissipative reports each part to its ledger channel through one of these.
template <typename Element>
class PowerOf : public PowerSource, public SliderPower {
public:
  using Reading = double (Element::*)(const SimTK::State&) const;
  /// The same readings of a plain motion (slider_form.hpp), where the element has them.
  using PlainReading = double (Element::*)(const SliderMotion&) const;
  PowerOf(const Element& element, Reading powerReading, Reading rateReading, PlainReading plainPower = nullptr,
          PlainReading plainRate = nullptr)
      : element_(element), power_(powerReading), rate_(rateReading), plainPower_(plainPower), plainRate_(plainRate) {}
  double calcPower(const SimTK::State& state) const override { return (element_.*power_)(state); }
  double calcPowerRate(const SimTK::State& state) const override { return (element_.*rate_)(state); }
  bool hasPlainForm() const override { return plainPower_ != nullptr && plainRate_ != nullptr; }
  double power(const SliderMotion& motion) const override { return (element_.*plainPower_)(motion); }
  double powerRate(const SliderMotion& motion) const override { return (element_.*plainRate_)(motion); }

private:
  const Element& element_;
  Reading power_, rate_;
  PlainReading plainPower_, plainRate_;
};

/// An element's own continuous states (Simbody Z variables it allocates and whose derivatives it
/// sets): the engine captures their values and rates at every step, interpolates them between
/// steps (cubic Hermite) for rows and events, and writes them back into every state it makes
/// from the dense output, so an element with states is never left stale at an event.
class ContinuousStates {
public:
  virtual ~ContinuousStates() = default;
  virtual std::size_t stateCount() const = 0;
  /// The states' values, `stateCount()` of them, into `values`.
  virtual void readStates(const SimTK::State& state, double* values) const = 0;
  /// Their time derivatives (the state realized through Velocity).
  virtual void readStateRates(const SimTK::State& state, double* rates) const = 0;
  virtual void writeStates(SimTK::State& state, const double* values) const = 0;
};

/// The gas's force on the piston, for elements that depend on it (the retractor's friction).
class GasForceSource {
public:
  virtual ~GasForceSource() = default;
  /// N, positive in retraction.
  virtual double calcGasForce(const SimTK::State& state) const = 0;
  /// dF/dt, N/s; the state is realized to Velocity.
  virtual double calcGasForceRate(const SimTK::State& state) const = 0;

protected:
  /// The power F·ẏ of the gas on `piston`'s slider, W, and its rate Ḟ·ẏ + F·ÿ, W/s.
  double gasPower(const SimTK::MobilizedBody& piston, const SimTK::State& state) const;
  double gasPowerRate(const SimTK::MobilizedBody& piston, const SimTK::State& state) const;
};

/// Gas pressure on a piston: a mobility force on its slider, r(t)·F(y) net of ambient, from
/// the gas law and the valve's opening fraction r (physics/valve_opening.hpp). Conservative
/// when the valve opens instantaneously in the drop zone's ambient (its potential energy is
/// then −W(y)); otherwise the ledger's gas work is the integral of its power, which the
/// WorkMeter keeps.
/// The ambient on a piston's back read at its cylinder's altitude (`environment.density:
/// altitude`): the gas force gains A·(p0 − p(h)), p0 the drop zone's pressure the gas law nets
/// out, h the cylinder's origin above the ground.
struct AltitudeAmbient {
  const environment::AirColumn* air = nullptr;  ///< null: the drop zone's ambient throughout
  SimTK::MobilizedBody cylinder;
  double groundHeight = 0;  ///< m, z in Ground of the ground
};

class GasPressureForce : public SimTK::Force::Custom::Implementation,
                         public PowerSource,
                         public GasForceSource,
                         public SliderForce,
                         public SliderPower {
public:
  GasPressureForce(SimTK::MobilizedBody piston, GasLaw gas, ValveOpening valve, AltitudeAmbient ambient = {});

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
  bool dependsOnlyOnPositions() const override { return valve_.instantaneous(); }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  double calcGasForce(const SimTK::State& state) const override;
  double calcGasForceRate(const SimTK::State& state) const override;

  /// The plain form (slider_form.hpp); the gas force and its rate there, N and N/s.
  PRSLS_INTERNAL void addLoads(const SliderMotion& motion, SliderLoads& loads) const override;
  PRSLS_INTERNAL double power(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double powerRate(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double gasForce(const SliderMotion& motion) const;
  PRSLS_INTERNAL double gasForceRate(const SliderMotion& motion) const;

private:
  template <typename Motion>
  PRSLS_INTERNAL double forceOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL double forceRateOn(const Motion& motion) const;
  /// The gas law's net force at a piston displacement (m), N, kept for the last displacement
  /// asked on each thread: an evaluation's force and power take it at the same displacement,
  /// and its power of the volume ratio was a twentieth of an elastic-line run.
  PRSLS_INTERNAL double netForceAt(double pistonDisplacement) const;
  SimTK::MobilizedBody piston_;
  GasLaw gas_;
  ValveOpening valve_;
  AltitudeAmbient ambient_;
  std::uint64_t identity_;  ///< netForceAt's key: unique in the process
};

/// The gas on the piston when the valve is an orifice (physics/valve_flow.hpp): the charge
/// (tank mass, cylinder mass, cylinder pressure) is three auxiliary state variables of its
/// own, integrated with the motion; the force is the cylinder's pressure net of ambient.
/// Not conservative: the ledger's gas work is the integral of its power.
class ChargedCylinderForce : public SimTK::Force::Custom::Implementation,
                             public PowerSource,
                             public GasForceSource,
                             public ContinuousStates {
public:
  ChargedCylinderForce(SimTK::MobilizedBody piston, ValveFlow valve, SimTK::SubsystemIndex forces)
      : piston_(piston), valve_(std::move(valve)), forces_(forces) {}

  void realizeTopology(SimTK::State& state) const override;
  void realizeAcceleration(const SimTK::State& state) const override;
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;

  double calcGasForce(const SimTK::State& state) const override;
  double calcGasForceRate(const SimTK::State& state) const override;

  GasCharge charge(const SimTK::State& state) const;
  /// Its rates; the state realized through Velocity.
  GasCharge chargeRate(const SimTK::State& state) const;
  void setCharge(SimTK::State& state, const GasCharge& charge) const;
  const ValveFlow& valve() const { return valve_; }

  /// The charge as three continuous states: tank mass, cylinder mass, cylinder pressure.
  std::size_t stateCount() const override { return 3; }
  void readStates(const SimTK::State& state, double* values) const override;
  void readStateRates(const SimTK::State& state, double* rates) const override;
  void writeStates(SimTK::State& state, const double* values) const override;
  /// The charge from those three values.
  static GasCharge chargeOf(const double* values) { return {values[0], values[1], values[2]}; }

private:
  SimTK::MobilizedBody piston_;
  ValveFlow valve_;
  SimTK::SubsystemIndex forces_;
  mutable SimTK::ZIndex firstZ_;  // set once, at topology
};

/// The retractor's seal and sheave friction (physics/retractor_friction.hpp) on the piston's
/// slider: a mobility force −f·σ(ẏ), so the piston and the payload it slides on feel it
/// equal and opposite. f follows the gas force, read from the gas element. Dissipative while
/// the piston retracts: its power −f·σ·ẏ is then never positive.
class RetractorFrictionForce : public SimTK::Force::Custom::Implementation,
                               public PowerSource,
                               public SliderForce,
                               public SliderPower {
public:
  RetractorFrictionForce(SimTK::MobilizedBody piston, const GasForceSource& gas, RetractorFriction friction)
      : piston_(piston), gas_(gas), plainGas_(dynamic_cast<const GasPressureForce*>(&gas)), friction_(friction) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  /// The friction on the piston along its slider, N (negative while it retracts).
  double calcFriction(const SimTK::State& state) const;

  /// The plain form, where the gas has one (not an orifice-fed cylinder's charge).
  PRSLS_INTERNAL bool hasPlainForm() const override { return plainGas_ != nullptr; }
  PRSLS_INTERNAL void addLoads(const SliderMotion& motion, SliderLoads& loads) const override;
  PRSLS_INTERNAL double power(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double powerRate(const SliderMotion& motion) const override;

private:
  /// −f(F)·σ(ẏ) and the rate of its power, from the gas force F and its rate.
  PRSLS_INTERNAL double frictionAt(double pistonRate, double gasForce) const;
  PRSLS_INTERNAL double powerRateAt(double pistonRate, double pistonAcceleration, double gasForce, double gasForceRate) const;
  SimTK::MobilizedBody piston_;
  const GasForceSource& gas_;
  const GasPressureForce* plainGas_;  ///< the gas, when it has a plain form
  RetractorFriction friction_;
};

/// Quadratic aerodynamic drag on a body's origin, −C1·r(h)·|v_rel|·v_rel, on its velocity
/// relative to the air, v_rel = v − W (in Ground; W the wind at the body's height and the time,
/// zero in still air), from a drag area; r = ρ(h)/ρ0 the density at the body's height relative
/// to the drop zone's (1 unless `environment.density: altitude`). Its power D·v splits in two:
/// D·v_rel, the drag's own, never positive (the drag channel), and D·W, the wind's work on the
/// body (the wind channel).
class QuadraticDragForce : public SimTK::Force::Custom::Implementation,
                           public PowerSource,
                           public SliderForce,
                           public SliderPower {
public:
  /// `wind` may be null (still air), `air` too (the drop zone's density throughout); heights
  /// above ground are z − `groundHeight` (m, Ground).
  QuadraticDragForce(SimTK::MobilizedBody body, double dragConstant, const environment::WindField* wind = nullptr,
                     double groundHeight = 0, const environment::AirColumn* air = nullptr);
  QuadraticDragForce(const QuadraticDragForce&) = delete;  // its wind power view refers to it
  QuadraticDragForce& operator=(const QuadraticDragForce&) = delete;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  /// D·v_rel, W, and its rate.
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  /// Drag force in Ground, N.
  SimTK::Vec3 calcDrag(const SimTK::State& state) const;
  /// The wind's power D·W on the body, W, and its rate (the wind's ledger channel).
  const PowerSource& windPower() const { return *windPower_; }
  /// C1 at the drop zone's density, N·s²/m²; the body's own is C1·r(h).
  double dragConstant() const { return dragConstant_; }
  const SimTK::MobilizedBody& body() const { return body_; }
  PRSLS_INTERNAL const environment::AirColumn* air() const { return air_; }
  PRSLS_INTERNAL double groundHeight() const { return groundHeight_; }
  /// The plain form (the wind's power view has one too).
  PRSLS_INTERNAL void addLoads(const SliderMotion& motion, SliderLoads& loads) const override;
  PRSLS_INTERNAL double power(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double powerRate(const SliderMotion& motion) const override;
  /// The drag and its rate (Ḋ, N/s in Ground) on any motion: Simbody's or a plain one.
  template <typename Motion>
  PRSLS_INTERNAL SimTK::Vec3 dragOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL SimTK::Vec3 dragRateOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL SimTK::Vec3 windOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL SimTK::Vec3 windRateOn(const Motion& motion) const;

private:
  template <typename Motion>
  PRSLS_INTERNAL double powerOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL double powerRateOn(const Motion& motion) const;
  SimTK::MobilizedBody body_;
  double dragConstant_;
  const environment::WindField* wind_;
  double groundHeight_;
  const environment::AirColumn* air_;
  std::shared_ptr<const PowerSource> windPower_;  // refers to this element (force_elements.cpp)
};

/// Uniform gravity on the matter of each body: its own mass, not the air a canopy carries
/// along (apparent mass has inertia but no weight). Replaces Force::Gravity, which weighs a
/// body's whole mass. g along −z of Ground.
class WeightOfMatter : public SimTK::Force::Custom::Implementation,
                       public PowerSource,
                       public SliderForce,
                       public SliderPower {
public:
  struct Weighed {
    SimTK::MobilizedBody body;
    double ownMass;  ///< kg
  };
  WeightOfMatter(std::vector<Weighed> bodies, double gravity) : bodies_(std::move(bodies)), gravity_(gravity) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  /// m·g·z of each body's origin (its mass centre).
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
  bool dependsOnlyOnPositions() const override { return true; }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  PRSLS_INTERNAL void addLoads(const SliderMotion& motion, SliderLoads& loads) const override;
  PRSLS_INTERNAL double power(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double powerRate(const SliderMotion& motion) const override;

private:
  template <typename Motion>
  PRSLS_INTERNAL double powerOn(const Motion& motion) const;
  template <typename Motion>
  PRSLS_INTERNAL double powerRateOn(const Motion& motion) const;
  std::vector<Weighed> bodies_;
  double gravity_;  ///< m/s²
};

/// The sum of several sources' power: one ledger channel for many elements.
class SumOfPowers : public PowerSource, public SliderPower {
public:
  void add(const PowerSource* source) {
    sources_.push_back(source);
    const auto* plain = dynamic_cast<const SliderPower*>(source);
    plain_.push_back(plain && plain->hasPlainForm() ? plain : nullptr);
  }
  bool empty() const { return sources_.empty(); }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  /// Plain when every source is.
  PRSLS_INTERNAL bool hasPlainForm() const override;
  PRSLS_INTERNAL double power(const SliderMotion& motion) const override;
  PRSLS_INTERNAL double powerRate(const SliderMotion& motion) const override;

private:
  std::vector<const PowerSource*> sources_;
  std::vector<const SliderPower*> plain_;  ///< each source's plain form, null where it has none
};

/// Vertical separation of two bodies' origins and its rates, for elements between them.
/// Sign: positive when `upper` is above `lower`; the elements' stretch grows with it.
struct VerticalSpan {
  SimTK::MobilizedBody lower, upper;
  double length(const SimTK::State& state) const;       ///< m
  double rate(const SimTK::State& state) const;         ///< m/s, state at Velocity
  double acceleration(const SimTK::State& state) const; ///< m/s², state at Acceleration
  /// The same of a plain motion.
  double length(const SliderMotion& motion) const {
    return motion.origin[upperRecord(motion)][2] - motion.origin[lowerRecord(motion)][2];
  }
  double rate(const SliderMotion& motion) const {
    return motion.velocity[upperRecord(motion)][2] - motion.velocity[lowerRecord(motion)][2];
  }
  double acceleration(const SliderMotion& motion) const {
    return motion.acceleration[upperRecord(motion)][2] - motion.acceleration[lowerRecord(motion)][2];
  }
  /// Keeps the two bodies' records in the solver's motions (SliderForce::placeBodies).
  void place(const SliderMotion& motion) const {
    lowerPlaced_ = static_cast<int>(motion.record(lower)), upperPlaced_ = static_cast<int>(motion.record(upper));
  }
  std::size_t lowerRecord(const SliderMotion& motion) const {
    return lowerPlaced_ >= 0 ? static_cast<std::size_t>(lowerPlaced_) : motion.record(lower);
  }
  std::size_t upperRecord(const SliderMotion& motion) const {
    return upperPlaced_ >= 0 ? static_cast<std::size_t>(upperPlaced_) : motion.record(upper);
  }

  // Written once, as the solver's equations are assembled (before any evaluation); −1: found
  // at each evaluation instead.
  mutable int lowerPlaced_ = -1, upperPlaced_ = -1;
};

/// A suspension line (or a bundle of them, or one segment of a lumped line): a tension-only
/// Kelvin–Voigt element along the vertical between two bodies. Stretch s = s0 + Δlength,
/// where s0 is its stretch at valve opening; tension T = k·s + c·ṡ when s > 0 and that is
/// positive, else 0: a slack line carries nothing, and a taut one never pushes. Its power
/// −T·ṡ splits into the spring's (−k·s₊·ṡ, the change of its elastic energy ½k·s₊²) and the
/// damper's (the rest, never positive), which the ledger keeps apart.
class TensionLine : public SimTK::Force::Custom::Implementation, public SliderForce, public SliderSwitches {
public:
  struct Properties {
    double stiffness = 0;        ///< k, N/m
    double damping = 0;          ///< c, N·s/m
    double initialStretch = 0;   ///< s0, m
  };
  TensionLine(VerticalSpan span, Properties properties, double initialLength);
  TensionLine(const TensionLine&) = delete;  // its power views refer to it
  TensionLine& operator=(const TensionLine&) = delete;

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

  double stretch(const SimTK::State& state) const;
  /// s = s0 + (length − the length at valve opening), m, of a span `length` m long.
  double stretchAt(double length) const { return properties_.initialStretch + length - initialLength_; }
  /// T ≥ 0, N; the state at Velocity.
  double tension(const SimTK::State& state) const;
  /// The same for a span of `length` m opening at `lengthRate` m/s (for interpolated instants).
  double tensionAt(double length, double lengthRate) const;
  const VerticalSpan& span() const { return span_; }
  const Properties& properties() const { return properties_; }

  /// The spring's part of the power (conservative) and the damper's (dissipative).
  const PowerSource& elasticPower() const { return elastic_; }
  const PowerSource& dampingPower() const { return damping_; }

  /// The spring's power −k·s₊·ṡ and its rate.
  double springPower(const SimTK::State& state) const;
  double springPowerRate(const SimTK::State& state) const;
  /// The damper's, −(T − k·s₊)·ṡ, and its rate.
  double damperPower(const SimTK::State& state) const;
  double damperPowerRate(const SimTK::State& state) const;
  /// The plain form: the same of a plain motion.
  PRSLS_INTERNAL void addLoads(const SliderMotion& motion, SliderLoads& loads) const override;
  PRSLS_INTERNAL double plainSpringPower(const SliderMotion& motion) const;
  PRSLS_INTERNAL double plainSpringPowerRate(const SliderMotion& motion) const;
  PRSLS_INTERNAL double plainDamperPower(const SliderMotion& motion) const;
  PRSLS_INTERNAL double plainDamperPowerRate(const SliderMotion& motion) const;
  /// Its law's two switches (slider_form.hpp): stretched (s > 0; the spring's energy and the
  /// powers' split turn there) and pulling (k·s + c·ṡ > 0); the line pulls where both are on.
  PRSLS_INTERNAL std::size_t switchCount() const override { return 2; }
  PRSLS_INTERNAL void switches(const SliderMotion& motion, double* out) const override;
  /// The span's two bodies.
  PRSLS_INTERNAL bool bodiesRead(std::vector<SimTK::MobilizedBody>& bodies) const override;
  PRSLS_INTERNAL void placeBodies(const SliderMotion& motion) const override { span_.place(motion); }

private:
  struct Branches {
    bool stretched, pulling;
  };
  /// The branches the integrator holds at `motion`, if it holds them.
  PRSLS_INTERNAL std::optional<Branches> heldBranches(const SliderMotion& motion) const;
  /// The powers and their rates from the span's length, its rate and its acceleration.
  PRSLS_INTERNAL double springPowerAt(double length, double rate) const;
  PRSLS_INTERNAL double springPowerRateAt(double length, double rate, double acceleration) const;
  PRSLS_INTERNAL double damperPowerAt(double length, double rate) const;
  PRSLS_INTERNAL double damperPowerRateAt(double length, double rate, double acceleration) const;
  VerticalSpan span_;
  Properties properties_;
  double initialLength_;  ///< the span at valve opening, m
  PowerOf<TensionLine> elastic_{*this, &TensionLine::springPower, &TensionLine::springPowerRate,
                                &TensionLine::plainSpringPower, &TensionLine::plainSpringPowerRate};
  PowerOf<TensionLine> damping_{*this, &TensionLine::damperPower, &TensionLine::damperPowerRate,
                                &TensionLine::plainDamperPower, &TensionLine::plainDamperPowerRate};
};

/// Integrates the power of each source into an auxiliary state variable z_i (the work done
/// since the start), at the integrator's accuracy. Applies no force.
class WorkMeter : public SimTK::Force::Custom::Implementation {
public:
  /// One work integral per source, or only for those `metered` marks (empty: all): a source
  /// left out reads as zero work and power. Each integral is a state variable, and the
  /// integrator's error norm is an RMS over all of them, so channels a model cannot use are
  /// better left out than carried as zeros.
  WorkMeter(SimTK::SubsystemIndex forces, std::vector<const PowerSource*> sources, std::vector<bool> metered = {});

  void realizeTopology(SimTK::State& state) const override;
  void realizeAcceleration(const SimTK::State& state) const override;
  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {}
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  /// Work done by source i since the start, J.
  double work(const SimTK::State& state, std::size_t source) const;
  void setWork(SimTK::State& state, std::size_t source, double work) const;
  /// Its power now, W (the state realized through Acceleration).
  double power(const SimTK::State& state, std::size_t source) const;
  /// The rate of that power, W/s.
  double powerRate(const SimTK::State& state, std::size_t source) const;
  /// The sources, and whether source i is metered (its work a state).
  const std::vector<const PowerSource*>& sources() const { return sources_; }
  bool metered(std::size_t source) const { return offsets_[source] >= 0; }

private:
  SimTK::SubsystemIndex forces_;
  std::vector<const PowerSource*> sources_;
  std::vector<int> offsets_;  // per source, its integral's place among the meter's z; −1 if not metered
  mutable SimTK::ZIndex firstZ_;  // set once, at topology
};

/// Fires when a slider's coordinate crosses a value in the given direction (+1 rising, −1
/// falling): the piston reaching full stroke, the payload reaching the ground. The engine acts
/// on it (lock or end); a locked slider never fires again.
class SliderCrossesEvent : public SimTK::TriggeredEventHandler {
public:
  SliderCrossesEvent(SimTK::MobilizedBody slider, double coordinate, int direction)
      : SimTK::TriggeredEventHandler(SimTK::Stage::Position), slider_(slider), coordinate_(coordinate) {
    if (direction > 0)
      getTriggerInfo().setTriggerOnFallingSignTransition(false);
    else
      getTriggerInfo().setTriggerOnRisingSignTransition(false);
    // Simbody would localize by bisection on its cubic interpolant, replacing the step's end
    // by an interpolated state; the engine instead localizes on the step's quintic dense
    // output, so Simbody is asked only to say which step holds the crossing.
    getTriggerInfo().setRequiredLocalizationTimeWindow(1e9);
  }
  SimTK::Real getValue(const SimTK::State& state) const override {
    if (slider_.isLocked(state)) return -1;
    return slider_.getOneQ(state, SimTK::MobilizerQIndex(0)) - coordinate_;
  }
  void handleEvent(SimTK::State&, SimTK::Real, bool& shouldTerminate) const override { shouldTerminate = true; }

private:
  SimTK::MobilizedBody slider_;
  double coordinate_;
};

/// The pulleys as a holonomic constraint on slider coordinates: Σ cᵢ·qᵢ = 0 (for the
/// retractor, N·y − yp − yc = 0: inextensible cables). Equivalent to Simbody's
/// CoordinateCoupler with a linear function, without its general function machinery,
/// which costs about 13 % more per realization (Simbody 3.7). SimbodySettings selects either;
/// they give the same run to round-off (tested).
class LinearCoordinateCoupling : public SimTK::Constraint::Custom::Implementation {
public:
  LinearCoordinateCoupling(SimTK::SimbodyMatterSubsystem& matter, const std::vector<SimTK::MobilizedBody>& sliders,
                           std::vector<double> coefficients);
  Implementation* clone() const override { return new LinearCoordinateCoupling(*this); }

  void calcPositionErrors(const SimTK::State& state, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQ,
                          SimTK::Array_<SimTK::Real>& perr) const override;
  void calcPositionDotErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDot,
                             SimTK::Array_<SimTK::Real>& pverr) const override;
  void calcPositionDotDotErrors(const SimTK::State& state,
                                const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDotDot,
                                SimTK::Array_<SimTK::Real>& paerr) const override;
  void addInPositionConstraintForces(const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

private:
  /// Σ cᵢ·value(i) over the constrained sliders.
  template <typename Value>
  double combine(Value value) const {
    double sum = 0;
    for (std::size_t i = 0; i < coefficients_.size(); ++i)
      sum += coefficients_[i] * value(SimTK::ConstrainedMobilizerIndex(static_cast<int>(i)));
    return sum;
  }

  std::vector<double> coefficients_;
};

}  // namespace prsls::multibody

PRSLS_PUBLIC_END
