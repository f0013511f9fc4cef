#include "prsls/scenario/quantities.hpp"

#include <cmath>
#include <sstream>

namespace prsls {
namespace {

using units::Dimension;
constexpr double kZero = -1e-300;  // a lower bound that admits zero
const auto always = [](const Scenario&) { return true; };

QuantityDeclaration quantity(std::string key, std::string label, std::optional<Dimension> dimension, std::string unit,
                             double lower, double upper, int digits, std::function<double*(Scenario&)> field,
                             std::function<bool(const Scenario&)> present = always) {
  return {std::move(key), std::move(label), dimension, std::move(unit), lower, upper, digits, std::move(field),
          std::move(present)};
}

/// The six quantities of an elastic line's section.
void addLineSection(std::vector<QuantityDeclaration>& d, const std::string& section, const std::string& what,
                    std::optional<Scenario::ElasticLine> Scenario::*line) {
  const auto has = [line](const Scenario& s) { return (s.*line).has_value(); };
  const auto of = [line](double Scenario::ElasticLine::*member) {
    return [line, member](Scenario& s) { return (s.*line) ? &((*(s.*line)).*member) : nullptr; };
  };
  d.push_back(quantity(section + ".length", what + " length (unstretched)", Dimension::Length, "ft", 0.01, 1000, 5,
                       of(&Scenario::ElasticLine::length), has));
  d.push_back(quantity(section + ".rated_load", what + " rated load", Dimension::Force, "lbf", 1, 1e7, 5,
                       of(&Scenario::ElasticLine::ratedLoad), has));
  d.push_back(quantity(section + ".elongation_at_rated_load", what + " elongation at rated load", std::nullopt, "", 1e-3,
                       1, 4, of(&Scenario::ElasticLine::elongationAtRatedLoad), has));
  d.push_back(quantity(section + ".damping_ratio", what + " damping ratio", std::nullopt, "", kZero, 10, 4,
                       of(&Scenario::ElasticLine::dampingRatio), has));
  d.push_back(quantity(section + ".weight", what + " weight", Dimension::Force, "lbf", kZero, 1e5, 4,
                       of(&Scenario::ElasticLine::weight), has));
}

/// The trigger's quantities (touchdown/trigger.hpp): a sensor's keys are present with it.
void addTriggerKeys(std::vector<QuantityDeclaration>& d) {
  const auto sensorIs = [](TriggerSensor sensor) { return [sensor](const Scenario& s) { return s.trigger.sensor == sensor; }; };
  const auto altimeter = sensorIs(TriggerSensor::Altimeter);
  const auto sensor = [](const Scenario& s) {
    return s.trigger.sensor == TriggerSensor::Probe || s.trigger.sensor == TriggerSensor::Altimeter;
  };
  using T = Scenario::Trigger;
  const auto field = [](double T::*member) { return [member](Scenario& s) { return &(s.trigger.*member); }; };
  d.push_back(quantity("trigger.threshold", "altimeter threshold", Dimension::Length, "ft", 0, 1000, 5, field(&T::threshold), altimeter));
  d.push_back(quantity("trigger.sample_rate", "altimeter sample rate", Dimension::Frequency, "Hz", 0.1, 1000, 4,
                       field(&T::sampleRate), altimeter));
  d.push_back(quantity("trigger.sample_phase", "first sample after the start", Dimension::Time, "s", kZero, 10, 4,
                       [](Scenario& s) { return s.trigger.samplePhase ? &*s.trigger.samplePhase : nullptr; },
                       [](const Scenario& s) { return s.trigger.samplePhase.has_value(); }));
  d.push_back(quantity("trigger.latency", "altimeter latency", Dimension::Time, "s", kZero, 10, 4, field(&T::latency), altimeter));
  d.push_back(quantity("trigger.noise", "altimeter white noise (sd)", Dimension::Length, "ft", kZero, 100, 4, field(&T::noise), altimeter));
  d.push_back(quantity("trigger.correlated_noise", "altimeter correlated noise (sd)", Dimension::Length, "ft", kZero, 100, 4,
                       field(&T::correlatedNoise), altimeter));
  d.push_back(quantity("trigger.correlation_time", "correlation time of the correlated noise", Dimension::Time, "s", 1e-3, 1000,
                       4, field(&T::correlationTime), altimeter));
  d.push_back(quantity("trigger.bias", "altimeter bias", Dimension::Length, "ft", -100, 100, 4, field(&T::bias), altimeter));
  d.push_back(quantity("trigger.resolution", "altimeter resolution", Dimension::Length, "ft", kZero, 10, 4,
                       field(&T::resolution), altimeter));
  d.push_back(quantity("trigger.dropout_probability", "probability of a lost sample", std::nullopt, "", kZero, 0.99, 4,
                       field(&T::dropoutProbability), altimeter));
  d.push_back(quantity("trigger.confirm", "consecutive readings to confirm", std::nullopt, "", 0, 100, 3, field(&T::confirm),
                       altimeter));
  d.push_back(quantity("trigger.terrain_offset", "terrain offset of the reading", Dimension::Length, "ft", -100, 100, 4,
                       field(&T::terrainOffset), altimeter));
  d.push_back(quantity("trigger.length", "probe length below the payload", Dimension::Length, "ft", 0.1, 1000, 5,
                       field(&T::probeLength), sensorIs(TriggerSensor::Probe)));
  d.push_back(quantity("trigger.firing_delay", "firing delay (decision to valve opening)", Dimension::Time, "s", kZero, 10, 4,
                       field(&T::firingDelay), sensor));
  d.push_back(quantity("trigger.firing_delay_sd", "firing delay's spread (sd)", Dimension::Time, "s", kZero, 10, 4,
                       field(&T::firingDelaySd), sensor));
  d.push_back(quantity("trigger.seed", "trigger draws' seed", std::nullopt, "", kZero, 9007199254740992.0, 17, field(&T::seed),
                       sensor));
}

/// The wind's quantities (environment/wind.hpp) and the planar model's (payload, line).
void addWindKeys(std::vector<QuantityDeclaration>& d) {
  using W = environment::WindSpec;
  const auto field = [](double W::*member) { return [member](Scenario& s) { return &(s.wind.*member); }; };
  const auto gustField = [](double W::Gust::*member) { return [member](Scenario& s) { return &(s.wind.gust.*member); }; };
  const auto profileIs = [](environment::WindProfile p) { return [p](const Scenario& s) { return s.wind.profile == p; }; };
  const auto dryden = [](const Scenario& s) { return s.wind.turbulence == environment::Turbulence::Dryden; };
  const auto gust = [](const Scenario& s) { return s.wind.gust.amplitude != 0; };
  // Up to a storm's (60 kn); drops stop far below it.
  d.push_back(quantity("wind.speed", "wind speed at the reference height (downwind +x)", Dimension::Velocity, "kn", kZero, 60, 5,
                       field(&W::speed)));
  d.push_back(quantity("wind.reference_height", "wind's reference height above ground", Dimension::Length, "ft", 0.1, 3000, 5,
                       field(&W::referenceHeight)));
  d.push_back(quantity("wind.exponent", "power law's exponent", std::nullopt, "", 0, 1, 4, field(&W::exponent),
                       profileIs(environment::WindProfile::PowerLaw)));
  d.push_back(quantity("wind.roughness_length", "log law's roughness length", Dimension::Length, "ft", 1e-5, 30, 4,
                       field(&W::roughnessLength), profileIs(environment::WindProfile::LogLaw)));
  d.push_back(quantity("wind.vertical", "vertical wind (updraft positive)", Dimension::Velocity, "ft/s", -50, 50, 4,
                       field(&W::vertical)));
  d.push_back(quantity("wind.turbulence_wind_20ft", "wind at 20 ft for Dryden's intensities", Dimension::Velocity, "kn", 0, 60,
                       4, field(&W::turbulenceWind20ft), dryden));
  d.push_back(quantity("wind.gust.amplitude", "gust amplitude (1 - cos)", Dimension::Velocity, "ft/s", -100, 100, 4,
                       gustField(&W::Gust::amplitude), gust));
  d.push_back(quantity("wind.gust.duration", "gust duration", Dimension::Time, "s", 1e-3, 100, 4, gustField(&W::Gust::duration),
                       gust));
  d.push_back(quantity("wind.gust.start_time", "gust start (from valve opening)", Dimension::Time, "s", -100, 3600, 4,
                       gustField(&W::Gust::startTime), gust));
  d.push_back(quantity("wind.seed", "turbulence draws' seed", std::nullopt, "", kZero, 9007199254740992.0, 17, field(&W::seed),
                       dryden));
  using P = Scenario::Payload;
  const auto payload = [](double P::*member) { return [member](Scenario& s) { return &(s.payload.*member); }; };
  d.push_back(quantity("payload.drag_area", "payload's drag area CD·S (planar models)", Dimension::Area, "ft^2", kZero, 1e4, 4,
                       payload(&P::dragArea)));
  d.push_back(quantity("payload.inertia", "payload's pitch inertia about its centre of gravity", Dimension::MomentOfInertia,
                       "slug*ft^2", kZero, 1e7, 4, payload(&P::pitchInertia)));
  d.push_back(quantity("payload.base_half_width", "half width of the payload's base (tip-over)", Dimension::Length, "ft", 0,
                       100, 4, payload(&P::baseHalfWidth), [](const Scenario& s) { return s.payload.baseHalfWidth > 0; }));
  d.push_back(quantity("payload.cg_height", "payload's centre of gravity above its base (tip-over)", Dimension::Length, "ft", 0,
                       100, 4, payload(&P::cgHeight), [](const Scenario& s) { return s.payload.cgHeight > 0; }));
  d.push_back(quantity("payload.initial_swing_angle", "line's swing from the vertical at valve opening (downwind +)",
                       Dimension::Angle, "deg", -60, 60, 4, payload(&P::initialSwingAngle)));
  d.push_back(quantity("payload.initial_swing_rate", "line's swing rate at valve opening", Dimension::AngularVelocity, "deg/s",
                       -360, 360, 4, payload(&P::initialSwingRate)));
  d.push_back(quantity("parachute.distance_from_payload", "payload attachment to the canopy's centre (planar models)",
                       Dimension::Length, "ft", 0.1, 1000, 5,
                       [](Scenario& s) { return s.parachute.distanceFromPayload ? &*s.parachute.distanceFromPayload : nullptr; },
                       [](const Scenario& s) { return s.parachute.distanceFromPayload.has_value(); }));
}

/// The landing's quantities (physics/landing_pad.hpp): each pad's keys are present with it.
void addLandingKeys(std::vector<QuantityDeclaration>& d) {
  using L = Scenario::Landing;
  const auto padIs = [](LandingPad pad) { return [pad](const Scenario& s) { return s.landing.pad == pad; }; };
  const auto honeycomb = padIs(LandingPad::Honeycomb), airbag = padIs(LandingPad::Airbag);
  const auto followed = [](const Scenario& s) { return s.landing.followed(); };

  const auto field = [](double L::*member) { return [member](Scenario& s) { return &(s.landing.*member); }; };
  const auto padded = [](const Scenario& s) { return s.landing.pad != LandingPad::None; };
  const auto soil = [](const Scenario& s) { return s.landing.surface == LandingSurface::Soil; };
  d.push_back(quantity("landing.soil_stiffness", "soil stiffness (secant, at 1 in)", Dimension::Stiffness, "lbf/in", 1, 1e9, 4,
                       field(&L::soilStiffness), soil));
  d.push_back(quantity("landing.soil_exponent", "soil's exponent n (F ∝ d^n)", std::nullopt, "", 0.99, 3, 3,
                       field(&L::soilExponent), soil));
  d.push_back(quantity("landing.soil_restitution", "soil's coefficient of restitution", std::nullopt, "", kZero, 1, 3,
                       field(&L::soilRestitution), soil));
  d.push_back(quantity("landing.pad_area", "honeycomb area", Dimension::Area, "ft^2", 1e-3, 1000, 5, field(&L::padArea), honeycomb));
  d.push_back(quantity("landing.pad_thickness", "honeycomb thickness", Dimension::Length, "in", 0.01, 240, 5,
                       field(&L::padThickness), honeycomb));
  d.push_back(quantity("landing.crush_stress", "honeycomb crush (plateau) stress", Dimension::Pressure, "psi", 0.01, 1e4, 5,
                       field(&L::crushStress), honeycomb));
  d.push_back(quantity("landing.usable_stroke_fraction", "usable stroke (fraction of the pad)", std::nullopt, "", 0.01, 1, 4,
                       field(&L::usableStrokeFraction), padded));
  d.push_back(quantity("landing.densified_stiffness", "bottomed-out pad stiffness", Dimension::Stiffness, "lbf/in", 1, 1e9,
                       4, field(&L::densifiedStiffness), padded));
  d.push_back(quantity("landing.bag_area", "airbag footprint", Dimension::Area, "ft^2", 1e-3, 1000, 5, field(&L::bagArea), airbag));
  d.push_back(quantity("landing.bag_height", "airbag height", Dimension::Length, "in", 0.1, 240, 5, field(&L::bagHeight), airbag));
  d.push_back(quantity("landing.bag_initial_pressure", "airbag pressure at contact (gauge)", Dimension::Pressure, "psi", kZero,
                       100, 4, field(&L::bagInitialPressure), airbag));
  d.push_back(quantity("landing.vent_area", "airbag vent area", Dimension::Area, "in^2", kZero, 1e5, 4, field(&L::ventArea), airbag));
  d.push_back(quantity("landing.vent_discharge_coefficient", "airbag vent discharge coefficient", std::nullopt, "", 0, 1, 3,
                       field(&L::ventDischargeCoefficient), airbag));
  d.push_back(quantity("landing.vent_burst_pressure", "airbag vent burst pressure (gauge)", Dimension::Pressure, "psi", kZero,
                       100, 4, field(&L::ventBurstPressure), airbag));
  d.push_back(quantity("landing.bag_specific_heat_ratio", "airbag gas ratio of specific heats", std::nullopt, "", 1, 1.7, 4,
                       field(&L::bagSpecificHeatRatio), airbag));
  d.push_back(quantity("landing.follow_for", "landing followed for (after contact)", Dimension::Time, "s", 1e-3, 60, 4,
                       field(&L::followFor), followed));
}

std::vector<QuantityDeclaration> declare() {
  std::vector<QuantityDeclaration> d;
  const auto orifice = [](const Scenario& s) { return s.retractor.valveModel == ValveModel::Orifice; };
  d.push_back(quantity("retractor.initial_pressure", "tank pressure (gauge)", Dimension::Pressure, "psi", 0.01, 1e4, 5,
                       [](Scenario& s) { return &s.retractor.initialGaugePressure; }));
  d.push_back(quantity("retractor.tank_volume", "tank volume", Dimension::Volume, "in^3", 0.01, 1e6, 5,
                       [](Scenario& s) { return &s.retractor.tankVolume; }));
  d.push_back(quantity("retractor.piston_radius", "piston radius", Dimension::Length, "in", 0.01, 60, 5,
                       [](Scenario& s) { return &s.retractor.pistonRadius; }));
  d.push_back(quantity("retractor.stroke", "stroke", Dimension::Length, "in", 0.1, 360, 5,
                       [](Scenario& s) { return &s.retractor.stroke; }));
  d.push_back(quantity("retractor.piston_weight", "piston, cross member and top pulleys", Dimension::Force, "lbf", 1e-3, 1e5,
                       5, [](Scenario& s) { return &s.retractor.pistonWeight; }));
  d.push_back(quantity("retractor.valve_opening_time", "valve opening time", Dimension::Time, "s", kZero, 10, 4,
                       [](Scenario& s) { return &s.retractor.valveOpeningTime; },
                       [](const Scenario& s) { return s.retractor.valveOpeningTime > 0; }));
  d.push_back(quantity("retractor.valve_flow_diameter", "valve passage diameter", Dimension::Length, "in", 1e-3, 12, 4,
                       [](Scenario& s) { return &s.retractor.valveFlowDiameter; }, orifice));
  d.push_back(quantity("retractor.valve_discharge_coefficient", "valve discharge coefficient", std::nullopt, "", 0, 1, 3,
                       [](Scenario& s) { return &s.retractor.valveDischargeCoefficient; }, orifice));
  d.push_back(quantity("retractor.cylinder_dead_volume", "cylinder dead volume", Dimension::Volume, "in^3", 1e-3, 1e6, 4,
                       [](Scenario& s) { return &s.retractor.cylinderDeadVolume; }, orifice));
  d.push_back(quantity("retractor.sheave_efficiency", "sheave efficiency", std::nullopt, "", 0.5, 1, 4,
                       [](Scenario& s) { return &s.retractor.sheaveEfficiency; },
                       [](const Scenario& s) { return s.retractor.sheaveEfficiency < 1; }));
  d.push_back(quantity("retractor.seal_friction", "seal friction", Dimension::Force, "lbf", kZero, 1e5, 4,
                       [](Scenario& s) { return &s.retractor.sealFriction; },
                       [](const Scenario& s) { return s.retractor.sealFriction > 0; }));
  d.push_back(quantity("payload.weight", "suspended weight (payload and retractor)", Dimension::Force, "lbf", 0.1, 1e5, 5,
                       [](Scenario& s) { return &s.payload.suspendedWeight; }));
  // Physical ranges: what a retractor, a cargo and a canopy can be, with room on both sides (a
  // 45 g payload, a 100,000 lbf platform, a 500 ft canopy, Mars's gravity and air). Beyond
  // them a run only takes minutes to say nothing (a weight of 1e-300 lbf, air of 1e-20 lb/ft³).
  d.push_back(quantity("parachute.diameter", "canopy diameter (nominal)", Dimension::Length, "ft", 0.1, 500, 5,
                       [](Scenario& s) { return &s.parachute.diameter; }));
  d.push_back(quantity("parachute.drag_coefficient", "drag coefficient", std::nullopt, "", 0.01, 3, 4,
                       [](Scenario& s) { return &s.parachute.dragCoefficient; }));
  d.push_back(quantity("parachute.porosity", "canopy porosity", std::nullopt, "", kZero, 0.5, 4,
                       [](Scenario& s) { return &s.parachute.porosity; },
                       [](const Scenario& s) { return s.parachute.apparentMass == ApparentMassModel::PorosityCorrected; }));
  d.push_back(quantity("parachute.canopy_weight", "canopy weight", Dimension::Force, "lbf", kZero, 1e5, 4,
                       [](Scenario& s) { return &s.parachute.canopyWeight; },
                       [](const Scenario& s) { return s.parachute.canopyWeight > 0; }));
  addLineSection(d, "suspension_lines", "suspension lines", &Scenario::suspensionLines);
  addLineSection(d, "risers", "riser", &Scenario::risers);
  d.push_back(quantity("gas.specific_heat_ratio", "ratio of specific heats k", std::nullopt, "", 1, 1.7, 4,
                       [](Scenario& s) { return &s.gas.specificHeatRatio; },
                       [](const Scenario& s) { return s.gas.process != GasProcess::Isothermal || s.retractor.valveModel == ValveModel::Orifice; }));
  d.push_back(quantity("gas.polytropic_exponent", "polytropic exponent n", std::nullopt, "", 1, 1.7, 4,
                       [](Scenario& s) { return &s.gas.polytropicExponent; },
                       [](const Scenario& s) { return s.gas.process == GasProcess::Polytropic; }));
  d.push_back(quantity("gas.initial_temperature", "charge temperature", Dimension::Temperature, "K", 100, 1000, 5,
                       [](Scenario& s) { return &s.gas.initialTemperature; }, orifice));
  d.push_back(quantity("gas.gas_constant", "specific gas constant", Dimension::GasConstant, "J/kg/K", 100, 5000, 5,
                       [](Scenario& s) { return &s.gas.gasConstant; }, orifice));
  const auto standardAir = [](const Scenario& s) { return s.environment.atmosphere == Atmosphere::Standard; };
  // From the Dead Sea's shore to above any drop zone; ISA deviations beyond ±60 K are not weather.
  d.push_back(quantity("environment.drop_zone_elevation", "drop zone elevation (above mean sea level)", Dimension::Length,
                       "ft", -1500, 30000, 5, [](Scenario& s) { return &s.environment.dropZoneElevation; }, standardAir));
  d.push_back(quantity("environment.temperature_offset", "temperature offset from the standard atmosphere",
                       Dimension::Temperature, "K", -60, 60, 4,
                       [](Scenario& s) { return &s.environment.temperatureOffset; }, standardAir));
  d.push_back(quantity("environment.ambient_pressure", "ambient pressure (absolute)", Dimension::Pressure, "psi", 0.05, 30,
                       5, [](Scenario& s) { return &s.environment.ambientPressure; }));
  d.push_back(quantity("environment.air_density", "air density", Dimension::Density, "lb/ft^3", 1e-4, 0.5, 5,
                       [](Scenario& s) { return &s.environment.airDensity; }));
  d.push_back(quantity("environment.gravity", "gravity", Dimension::Acceleration, "ft/s^2", 1, 100, 5,
                       [](Scenario& s) { return &s.environment.gravity; }));
  addWindKeys(d);
  d.push_back(quantity("simulation.piston_step", "piston step between stations", Dimension::Length, "in", 0, 360, 4,
                       [](Scenario& s) { return &s.simulation.pistonStep; },
                       [](const Scenario& s) { return s.simulation.scheme != Scheme::Adaptive; }));
  d.push_back(quantity("simulation.max_time", "longest time simulated", Dimension::Time, "s", 0, 3600, 4,
                       [](Scenario& s) { return &s.simulation.maxTime; }));
  d.push_back(quantity("simulation.activation_height", "activation height", Dimension::Length, "ft", 0, 1e4, 5,
                       [](Scenario& s) { return s.simulation.activationHeight ? &*s.simulation.activationHeight : nullptr; },
                       [](const Scenario& s) { return s.simulation.activationHeight.has_value(); }));
  d.push_back(quantity("simulation.start_height", "height at the run's start in steady descent", Dimension::Length, "ft",
                       0, 1e4, 5, [](Scenario& s) { return s.simulation.startHeight ? &*s.simulation.startHeight : nullptr; },
                       [](const Scenario& s) { return s.simulation.startHeight.has_value(); }));
  addTriggerKeys(d);
  addLandingKeys(d);
  return d;
}

}  // namespace

const std::vector<QuantityDeclaration>& quantityDeclarations() {
  static const std::vector<QuantityDeclaration> declarations = declare();
  return declarations;
}

const QuantityDeclaration* findQuantity(const std::string& key) {
  for (const QuantityDeclaration& declaration : quantityDeclarations())
    if (declaration.key == key) return &declaration;
  return nullptr;
}

std::string compactNumber(double value) {
  if (value != 0 && std::abs(value) >= 1e5) {
    const double exponent = std::round(std::log10(std::abs(value)));
    if (std::abs(value - std::copysign(std::pow(10.0, exponent), value)) <= 1e-12 * std::abs(value))
      return std::string(value < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(exponent));
  }
  std::ostringstream text;
  text.precision(6);
  text << value;
  std::string out = text.str();
  for (const char* from : {"e+0", "e+", "e-0"}) {
    const std::size_t at = out.find(from);
    if (at != std::string::npos) out.replace(at, std::string(from).size(), std::string(from) == "e-0" ? "e-" : "e");
  }
  return out;
}

std::string rangeText(const QuantityDeclaration& d) {
  const bool zero = d.lowerExclusive < 0 && d.lowerExclusive > -1e-200;
  std::string text = zero ? "from 0 to " : "above " + compactNumber(d.lowerExclusive) + " and at most ";
  text += compactNumber(d.upperInclusive);
  if (!d.unit.empty()) text += " " + d.unit;
  return text;
}

}  // namespace prsls
