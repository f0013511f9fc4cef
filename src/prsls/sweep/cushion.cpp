#include "prsls/sweep/cushion.hpp"

#include "prsls/physics/three_mass_system.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/touchdown/trigger.hpp"

namespace prsls {
namespace {

constexpr double kStandardGravity = 9.80665;
/// m: a honeycomb no landing here bottoms out on (the key's largest, 240 in).
constexpr double kDeepestPad = 240 * 0.0254;
/// The found thickness is verified a hair thicker than the crush over the usable fraction.
constexpr double kVerificationMargin = 1e-9;

CushionLanding landOn(Scenario scenario, Engine engine) {
  scenario.landing.padThickness = kDeepestPad;
  const RunResult deep = runEngine(engine, scenario, {});
  if (!deep.landing)
    throw InputError(scenario.sourceFile, scenario.lineOf("landing.pad"), "landing.pad",
                     "the drop did not reach the ground within simulation.max_time; expected a longer max_time");
  CushionLanding landing;
  landing.contactSpeed = deep.landing->contactSpeed;
  landing.thickness = deep.landing->strokeUsed / scenario.landing.usableStrokeFraction * (1 + kVerificationMargin);
  if (deep.landing->bottomedOut || landing.thickness > kDeepestPad)
    throw InputError(scenario.sourceFile, scenario.lineOf("landing.crush_stress"), "landing.crush_stress",
                     "even 240 in of this honeycomb bottoms out at the load factor's area; expected a larger crush stress "
                     "or g limit");
  scenario.landing.padThickness = landing.thickness;
  const RunResult verified = runEngine(engine, scenario, {});
  landing.strokeUsed = verified.landing->strokeUsed;
  landing.peakLoadFactor = verified.landing->peakLoadFactor;
  landing.peakLoadFactorFiltered = verified.landing->peakLoadFactorFiltered;
  landing.bottomedOut = verified.landing->bottomedOut;
  for (const Station& row : verified.history)
    if (row.time >= verified.landing->contactTime) {
      landing.timeAfterContact.push_back(row.time - verified.landing->contactTime);
      landing.loadFactor.push_back((row.motion.payloadAcceleration + scenario.environment.gravity) / kStandardGravity);
    }
  landing.activationHeight = scenario.simulation.activationHeight;
  if (!scenario.simulation.valveOpens || scenario.trigger.sensor == TriggerSensor::None) landing.activationHeight.reset();
  return landing;
}

}  // namespace

CushionStudy studyCushion(const Scenario& scenario, double loadFactorLimit, Engine engine) {
  if (scenario.landing.pad != LandingPad::Honeycomb)
    throw InputError(scenario.sourceFile, scenario.lineOf("landing.pad"), "landing.pad",
                     std::string("expected honeycomb for a cushion study (its crush stress), got ") +
                         toString(scenario.landing.pad));
  const ThreeMassSystem system(scenario);
  CushionStudy study;
  study.loadFactorLimit = loadFactorLimit;
  study.crushStress = scenario.landing.crushStress;
  study.area = loadFactorLimit * (system.payloadMass() + system.pistonMass()) * kStandardGravity / study.crushStress;
  Scenario pad = scenario;
  pad.landing.padArea = study.area;

  Scenario flight = pad;  // the best height: the activation study's optimum of the flight
  flight.landing = Scenario::Landing{};
  flight.trigger = Scenario::Trigger{};
  const std::optional<ActivationStudy> activation = activationStudyOf(engine, flight);
  if (!activation || activation->grid.empty())
    throw InputError(scenario.sourceFile, scenario.lineOf("retractor.initial_pressure"), "retractor",
                     "the retraction has no activation height to fire at (it stalls or never reaches full stroke); "
                     "expected a retractor that retracts");
  Scenario retracting = pad;
  retracting.trigger = Scenario::Trigger{};
  retracting.simulation.activationHeight = activation->optimal.activationHeight;
  study.withRetraction = landOn(retracting, engine);

  study.withoutRetraction = landOn(withoutRetraction(pad), engine);
  return study;
}

}  // namespace prsls
