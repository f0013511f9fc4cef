#include "prsls/scenario/scenario.hpp"

#include <sstream>

#include "prsls/environment/detail/wind_field.hpp"
#include "prsls/environment/standard_atmosphere.hpp"
#include "prsls/scenario/detail/bundled_model.hpp"
#include "prsls/scenario/units.hpp"

namespace prsls {

const char* toString(GasProcess process) {
  switch (process) {
    case GasProcess::Adiabatic: return "adiabatic";
    case GasProcess::Isothermal: return "isothermal";
    case GasProcess::Polytropic: return "polytropic";
  }
  return "";
}

std::vector<ScenarioExtension> beyondThreeMassModel(const Scenario& s) {
  std::vector<ScenarioExtension> extensions;
  if (s.retractor.valveModel == ValveModel::Orifice) {
    extensions.push_back({"retractor.valve_model", "an orifice valve (the gas flows into the cylinder)"});
  } else if (s.retractor.valveOpeningTime > 0) {
    std::ostringstream seconds;
    seconds << s.retractor.valveOpeningTime;
    extensions.push_back({"retractor.valve_opening_time", "a valve opening over " + seconds.str() + " s"});
  }
  if (s.parachute.canopyWeight > 0) extensions.push_back({"parachute.canopy_weight", "the canopy's own weight"});
  // The air at altitude runs on the adaptive scheme in flight; the station schemes' closed forms
  // and the analytic landing hold the density.
  if (s.environment.density == DensityReference::Altitude && (s.simulation.scheme != Scheme::Adaptive || s.landing.followed()))
    extensions.push_back({"environment.density",
                          s.landing.followed() ? "air read at altitude onto a landing pad"
                                               : "air read at altitude on the " + std::string(toString(s.simulation.scheme)) +
                                                     " scheme (its closed forms hold the density; the adaptive scheme reads it)"});
  // The analytic engine's air moves only up or down, steadily: a horizontal wind, a gust and the
  // planar model's swing are the multibody engine's (a horizontal wind on the planar model).
  if (environment::windBlowsSideways(s.wind))
    extensions.push_back({"wind", "a horizontal wind (the planar model, models/prsls-planar.urdf)"});
  else if (s.wind.gust.amplitude != 0)
    extensions.push_back({"wind.gust", "a gust (air that changes in time)"});
  if (s.payload.initialSwingAngle != 0 || s.payload.initialSwingRate != 0)
    extensions.push_back({"payload.initial_swing_angle", "a swinging payload (the planar model)"});
  if (s.payload.dragArea > 0) extensions.push_back({"payload.drag_area", "the payload's own drag (the planar model)"});
  if (s.parachute.distanceFromPayload)
    extensions.push_back({"parachute.distance_from_payload", "the canopy's distance (the planar model)"});
  return extensions;
}

const char* toString(LandingPad pad) {
  switch (pad) {
    case LandingPad::None: return "none";
    case LandingPad::Honeycomb: return "honeycomb";
    case LandingPad::Airbag: return "airbag";
  }
  return "";
}

const char* toString(ValveModel model) { return model == ValveModel::PressureRamp ? "pressure_ramp" : "orifice"; }

const char* toString(ApparentMassModel model) {
  return model == ApparentMassModel::Hemisphere ? "hemisphere" : "porosity_corrected";
}

const char* toString(TriggerSensor sensor) {
  switch (sensor) {
    case TriggerSensor::Ideal: return "ideal";
    case TriggerSensor::Probe: return "probe";
    case TriggerSensor::Altimeter: return "altimeter";
    case TriggerSensor::None: return "none";
  }
  return "ideal";
}

const char* toString(Formulation formulation) {
  return formulation == Formulation::Report ? "report" : "consistent";
}

std::optional<Formulation> formulationNamed(const std::string& word) {
  if (word == "report" || word == "seed") return Formulation::Report;
  if (word == "consistent") return Formulation::Consistent;
  return std::nullopt;
}

std::string formulationWordNotice(const std::string& word) {
  return word == "seed" ? "'seed' is deprecated: it names the report's formulation, now 'report'" : "";
}

const char* toString(Scheme scheme) {
  switch (scheme) {
    case Scheme::Listing: return "listing";
    case Scheme::Refined: return "refined";
    case Scheme::Adaptive: return "adaptive";
  }
  return "";
}

Scenario::Environment reportEnvironment() {
  using units::Dimension;
  Scenario::Environment environment;
  environment.ambientPressure = units::toSI(14.7, "psi", Dimension::Pressure);
  // The listing takes 0.07648 as the specific weight of air and divides by its g, 32.174
  // ft/s², to get slug/ft³; that differs from 0.07648 lbm/ft³ by 1.5e-6 (the standard g is
  // 32.17405 ft/s²). The default keeps the listing's value so that defaults reproduce it.
  environment.airDensity = units::toSI(0.07648 / 32.174, "slug/ft^3", Dimension::Density);
  environment.gravity = units::toSI(32.174, "ft/s^2", Dimension::Acceleration);
  return environment;
}

void deriveAtmosphere(Scenario& scenario) {
  Scenario::Environment& e = scenario.environment;
  if (e.atmosphere != Atmosphere::Standard) return;
  const environment::AirState air = environment::standardAtmosphere(e.dropZoneElevation, e.temperatureOffset);
  e.ambientPressure = air.pressure;
  e.airDensity = air.density;
  e.airTemperature = air.temperature;
  if (!scenario.chargeTemperatureGiven) scenario.gas.initialTemperature = air.temperature;
}

bool needsPlanarModel(const Scenario& s) {
  return environment::windBlowsSideways(s.wind) || s.payload.initialSwingAngle != 0 || s.payload.initialSwingRate != 0 || s.payload.dragArea > 0 ||
         s.parachute.distanceFromPayload.has_value();
}

void chooseBundledModel(Scenario& scenario) {
  if (scenario.modelGiven || scenario.modelFile.empty()) return;
  const std::size_t slash = scenario.modelFile.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : scenario.modelFile.substr(0, slash + 1);
  scenario.modelFile = folder + (needsPlanarModel(scenario) ? "prsls-planar.urdf" : "prsls.urdf");
}

std::vector<std::string> inputsOf(const Scenario& scenario) {
  std::vector<std::string> inputs;
  if (!scenario.sourceFile.empty()) inputs.push_back(scenario.sourceFile);
  if (!scenario.modelFile.empty()) inputs.push_back(scenario.modelFile);
  return inputs;
}

}  // namespace prsls
