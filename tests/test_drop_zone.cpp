// The drop zone: the U.S. Standard Atmosphere 1976 against its published tables, the drop
// zone's air in the scenario and in both engines, and its keys' refusals.
#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include "prsls/engines/run_engine.hpp"
#include "prsls/environment/detail/air_column.hpp"
#include "prsls/environment/standard_atmosphere.hpp"
#include "prsls/physics/gas_law.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/scenario/units.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

using environment::standardAtmosphere;

/// True when `value` printed to `significant` digits is `published`: within half a unit of its
/// last printed digit.
bool printsAs(double value, double published, int significant) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(published))) - (significant - 1));
  return std::abs(value - published) <= 0.5 * unit * (1 + 1e-9);
}

TEST(StandardAtmosphere, DensitiesAreThe1976TablesToTheirLastPrintedDigit) {
  // U.S. Standard Atmosphere 1976, Table I (geometric altitude, metric units), kg/m³.
  const struct {
    double altitude, density;
  } table[] = {{0, 1.2250}, {1000, 1.1117}, {1500, 1.0581}, {5000, 0.73643},
               {11000, 0.36480}, {15000, 0.19476}, {20000, 0.08891}};
  for (const auto& row : table) {
    const double density = standardAtmosphere(row.altitude).density;
    EXPECT_TRUE(printsAs(density, row.density, row.altitude == 20000 ? 4 : 5))
        << row.altitude << " m: " << density << " against " << row.density;
  }
}

TEST(StandardAtmosphere, SeaLevelIsTheStandardsOwnConstantsInEitherUnits) {
  const auto air = standardAtmosphere(0);
  EXPECT_DOUBLE_EQ(air.temperature, 288.15);
  EXPECT_DOUBLE_EQ(air.pressure, 101325.0);
  // The English table's sea level: 518.67 °R, 2116.2 lb/ft², 0.0023769 slug/ft³, 14.696 psi.
  EXPECT_NEAR(air.temperature * 1.8, 518.67, 1e-9);
  EXPECT_TRUE(printsAs(units::fromSI(air.pressure, "lbf/ft^2", units::Dimension::Pressure), 2116.2, 5));
  EXPECT_TRUE(printsAs(units::fromSI(air.density, "slug/ft^3", units::Dimension::Density), 0.0023769, 5));
  EXPECT_TRUE(printsAs(units::fromSI(air.pressure, "psi", units::Dimension::Pressure), 14.696, 5));
}

TEST(StandardAtmosphere, TemperatureFallsAtTheLapseRateOfGeopotentialNotGeometricAltitude) {
  // At 5000 ft geometric the geopotential altitude is 1.2 ft lower (r0·z/(r0 + z)).
  const double z = 5000 * 0.3048;
  const double h = environment::geopotentialAltitude(z);
  EXPECT_NEAR(z - h, z * z / (6356766.0 + z), 1e-9);
  EXPECT_NEAR(standardAtmosphere(z).temperature, 288.15 - 0.0065 * h, 1e-12);
  // 11 km geopotential is the tropopause: 216.65 K, the layer above isothermal.
  const double tropopause = 6356766.0 * 11000 / (6356766.0 - 11000);
  EXPECT_NEAR(standardAtmosphere(tropopause).temperature, 216.65, 1e-9);
  EXPECT_NEAR(standardAtmosphere(tropopause + 3000).temperature, 216.65, 1e-12);
}

TEST(StandardAtmosphere, PressureIsContinuousAcrossEveryLayerBase) {
  for (double base : {11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0}) {
    const double z = 6356766.0 * base / (6356766.0 - base);  // that base's geometric altitude
    const double below = standardAtmosphere(z - 1e-3).pressure, above = standardAtmosphere(z + 1e-3).pressure;
    EXPECT_NEAR(above / below, 1.0, 1e-6) << base;
  }
}

TEST(StandardAtmosphere, AnOffsetKeepsThePressureAndDividesTheDensityByTheTemperature) {
  const auto standard = standardAtmosphere(1524), hot = standardAtmosphere(1524, 15);
  EXPECT_DOUBLE_EQ(hot.pressure, standard.pressure);
  EXPECT_DOUBLE_EQ(hot.temperature, standard.temperature + 15);
  EXPECT_NEAR(hot.density / standard.density, standard.temperature / hot.temperature, 1e-15);
}

TEST(StandardAtmosphere, AltitudesOutsideTheStandardAreRefused) {
  EXPECT_THROW(standardAtmosphere(-5001), std::invalid_argument);
  EXPECT_THROW(standardAtmosphere(86001), std::invalid_argument);
  EXPECT_THROW(standardAtmosphere(std::nan("")), std::invalid_argument);
  EXPECT_THROW(standardAtmosphere(0, -288), std::invalid_argument);
}

/// The Tustin scenario with an environment section of `environment`'s lines.
Scenario tustinIn(const std::string& environment, const std::string& more = "") {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  return loadScenarioText(text + "environment:\n" + environment + more, "dz.yaml");
}

TEST(DropZone, TheStandardAtmosphereGivesTheDropZonesAirToTheScenario) {
  const Scenario s = tustinIn("  atmosphere: standard\n  drop_zone_elevation: 5000 ft\n  temperature_offset: 15 K\n");
  const auto air = standardAtmosphere(1524, 15);
  EXPECT_DOUBLE_EQ(s.environment.airDensity, air.density);
  EXPECT_DOUBLE_EQ(s.environment.ambientPressure, air.pressure);
  EXPECT_DOUBLE_EQ(s.environment.airTemperature, air.temperature);
  EXPECT_DOUBLE_EQ(s.gas.initialTemperature, air.temperature);  // the charge is at the air's
}

TEST(DropZone, TerminalVelocityGoesAsOneOverTheRootOfTheDensity) {
  const Scenario low = tustinIn("  atmosphere: standard\n");
  const Scenario high = tustinIn("  atmosphere: standard\n  drop_zone_elevation: 5000 ft\n");
  const double ratio = ThreeMassSystem(high).terminalVelocity() / ThreeMassSystem(low).terminalVelocity();
  EXPECT_NEAR(ratio, std::sqrt(low.environment.airDensity / high.environment.airDensity), 1e-12);
  EXPECT_NEAR(ratio, 1.0773, 5e-4);  // about 8 % faster at 5000 ft
}

TEST(DropZone, TheChargeIsAGaugePressureAgainstTheDropZonesAmbient) {
  // The net force at zero travel is the gauge pressure on the piston whatever the ambient: the
  // tank holds Pg + Pa(drop zone) and the ambient pushes back with Pa(drop zone).
  const Scenario low = tustinIn("  atmosphere: standard\n");
  const Scenario high = tustinIn("  atmosphere: standard\n  drop_zone_elevation: 10000 ft\n");
  const double area = M_PI * std::pow(low.retractor.pistonRadius, 2);
  for (const Scenario* s : {&low, &high}) {
    const GasLaw gas(s->retractor, s->gas, s->environment.ambientPressure);
    EXPECT_NEAR(gas.stateAt(0).force, area * s->retractor.initialGaugePressure, 1e-9 * area * s->retractor.initialGaugePressure);
    EXPECT_NEAR(gas.stateAt(0).absolutePressure, s->retractor.initialGaugePressure + s->environment.ambientPressure, 1e-6);
  }
  // Higher up the charge holds less absolute pressure but the ambient pushes back less: per
  // pascal of ambient the charge's expansion gives E = ∫(Vi/V)^k dV over the stroke and the
  // back pressure takes A·S > E, so the net work grows by (A·S − E)·ΔPa (closed form, §4).
  const double vi = low.retractor.tankVolume, k = low.gas.specificHeatRatio, stroke = low.retractor.stroke;
  const double v = vi + area * stroke;
  const double expansionPerPascal = std::pow(vi, k) * (std::pow(v, 1 - k) - std::pow(vi, 1 - k)) / (1 - k);
  const double gained = (low.environment.ambientPressure - high.environment.ambientPressure) * (area * stroke - expansionPerPascal);
  const double workHigh = GasLaw(high.retractor, high.gas, high.environment.ambientPressure).stateAt(stroke).work;
  const double workLow = GasLaw(low.retractor, low.gas, low.environment.ambientPressure).stateAt(stroke).work;
  EXPECT_GT(gained, 0);
  EXPECT_NEAR(workHigh - workLow, gained, 1e-9 * workLow);
}

TEST(DropZone, BothEnginesAgreeAtAHotHighDropZone) {
  const Scenario s = loadScenarioFile(test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft.yaml"));
  const RunResult analytic = runEngine(Engine::Analytic, s), multibody = runEngine(Engine::Simbody, s);
  EXPECT_NEAR(multibody.terminalVelocity / analytic.terminalVelocity, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(analytic.airDensity, s.environment.airDensity);
  EXPECT_DOUBLE_EQ(multibody.airDensity, s.environment.airDensity);
  ASSERT_FALSE(analytic.history.empty());
  ASSERT_FALSE(multibody.history.empty());
  double analyticLeast = 1e9, multibodyLeast = 1e9;
  for (const Station& row : analytic.history) analyticLeast = std::min(analyticLeast, std::abs(row.motion.payloadVelocity));
  for (const Station& row : multibody.history) multibodyLeast = std::min(multibodyLeast, std::abs(row.motion.payloadVelocity));
  EXPECT_NEAR(multibodyLeast / analyticLeast, 1.0, 1e-5);
}

TEST(DropZone, TheReportsAirIsTheDefaultAndUnchanged) {
  const Scenario s = test::tustin();
  EXPECT_EQ(s.environment.atmosphere, Atmosphere::Report);
  EXPECT_DOUBLE_EQ(s.environment.airDensity, reportEnvironment().airDensity);
  EXPECT_DOUBLE_EQ(s.environment.ambientPressure, reportEnvironment().ambientPressure);
  EXPECT_DOUBLE_EQ(s.gas.initialTemperature, 288.15);
}

/// The one-line refusal of the Tustin scenario with `environment`, or "" when it loads.
std::string refusal(const std::string& environment) {
  try {
    tustinIn(environment);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(DropZone, TheStandardAtmosphereRefusesTheReportsOwnAirKeysByName) {
  const std::string density = refusal("  atmosphere: standard\n  air_density: 0.07 lb/ft^3\n");
  EXPECT_NE(density.find("environment.air_density"), std::string::npos) << density;
  EXPECT_NE(density.find("atmosphere standard"), std::string::npos) << density;
  const std::string pressure = refusal("  atmosphere: standard\n  ambient_pressure: 12 psi\n");
  EXPECT_NE(pressure.find("environment.ambient_pressure"), std::string::npos) << pressure;
}

TEST(DropZone, AnElevationOrOffsetWithoutTheStandardAtmosphereIsRefused) {
  const std::string elevation = refusal("  drop_zone_elevation: 5000 ft\n");
  EXPECT_NE(elevation.find("environment.drop_zone_elevation"), std::string::npos) << elevation;
  const std::string offset = refusal("  atmosphere: report\n  temperature_offset: 10 K\n");
  EXPECT_NE(offset.find("environment.temperature_offset"), std::string::npos) << offset;
}

TEST(DropZone, ElevationsAndOffsetsBeyondTheirRangesAndUnknownAtmospheresAreRefused) {
  EXPECT_NE(refusal("  atmosphere: standard\n  drop_zone_elevation: 40000 ft\n").find("at most 30000 ft"), std::string::npos);
  EXPECT_NE(refusal("  atmosphere: standard\n  temperature_offset: -70 K\n").find("environment.temperature_offset"),
            std::string::npos);
  EXPECT_NE(refusal("  atmosphere: standard\n  temperature_offset: 10 degC\n").find("environment.temperature_offset"),
            std::string::npos);
  EXPECT_NE(refusal("  atmosphere: isa\n").find("environment.atmosphere"), std::string::npos);
}

TEST(DropZone, ASweepOverElevationGivesEachCaseItsAir) {
  const auto dir = test::scratchFolder("prsls-dz-sweep-");
  std::ofstream(dir / "base.yaml") << test::slurp(test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft.yaml"));
  std::ofstream(dir / "sweep.yaml") << "base: base.yaml\ngrid:\n  environment.drop_zone_elevation: [0 ft, 5000 ft, 10000 ft]\n";
  const auto ran = test::runPrsls({"sweep", (dir / "sweep.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(ran.code, 0) << ran.err;
  const std::string csv = test::slurp(dir / "out/sweep.csv");
  for (double feet : {0.0, 5000.0, 10000.0}) {
    const auto air = standardAtmosphere(feet * 0.3048, 15);
    char text[64];
    *std::to_chars(text, text + sizeof text - 1, air.density).ptr = '\0';  // shortest round trip, as written
    EXPECT_NE(csv.find(std::string(",") + text + ","), std::string::npos) << feet << " ft: " << text;
  }
}

// --- environment.density: altitude --------------------------------------------------------

TEST(AirColumn, ItsRatiosAndSlopesAreTheStandardsOwnAtEveryHeight) {
  for (const double elevation : {0.0, 1524.0, 3048.0, 9000.0})
    for (const double offset : {0.0, 15.0, -20.0}) {
      const environment::AirColumn air(elevation, offset);
      const double ground = standardAtmosphere(elevation, offset).density;
      for (const double height : {0.0, 4.0, 30.0, 300.0, 1500.0}) {
        const auto at = [&](double h) { return standardAtmosphere(elevation + h, offset); };
        EXPECT_DOUBLE_EQ(air.densityRatio(height), at(height).density / ground);
        EXPECT_DOUBLE_EQ(air.pressure(height), at(height).pressure);
        // The closed-form slopes against central differences of the tables' own formulas.
        const double step = 0.05;
        const double densitySlope = (at(height + step).density - at(height - step).density) / (2 * step) / ground;
        const double pressureSlope = (at(height + step).pressure - at(height - step).pressure) / (2 * step);
        EXPECT_NEAR(air.densityRatioSlope(height) / densitySlope, 1.0, 1e-7) << elevation << " m + " << height << " m";
        EXPECT_NEAR(air.pressureSlope(height) / pressureSlope, 1.0, 1e-7) << elevation << " m + " << height << " m";
      }
    }
  // About −9.6e-5 per metre at sea level (2.9e-5 a foot): the figure docs/theory.md §2 states.
  EXPECT_NEAR(environment::AirColumn(0, 0).densityRatioSlope(0), -9.6e-5, 0.1e-5);
}

/// The Tustin retractor at a drop zone `elevation` ft up, fired at `feet`, its air read as
/// `density` says (consistent formulation: the multibody engine's).
Scenario tustinAtAltitude(const std::string& density, double feet, double elevation = 10000) {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  std::ostringstream more;
  more << "environment:\n  atmosphere: standard\n  drop_zone_elevation: " << elevation
       << " ft\n  temperature_offset: 10 K\n  density: " << density << "\nsimulation:\n  max_time: 4 s\n  activation_height: " << feet
       << " ft\n";
  return loadScenarioText(text + more.str(), test::sourcePath("assets/scenarios/alt.yaml"), test::sourcePath("assets/scenarios"));
}

/// The drop at altitude solved apart from the engine, from the 1976 tables alone: payload yp
/// (up) and piston y (relative, retracting) as generalized coordinates, the canopy at
/// yc = N·y − yp (down), kinetic energy ½·q̇ᵀM(q)q̇ with the canopy's apparent mass
/// Mc(h) = Mc0·ρ(h)/ρ0 at its height h = H + 8 m − yc (the bundled model's canopy), so that
/// Lagrange's equations read M·q̈ = Q + ½·Mc'(h)·ẏc²·c, c = ∂ẏc/∂q̇ = (−1, N); the drag
/// C1·ρ(h)/ρ0·ẏc² and the gas force net of the ambient at the cylinder's height. At full stroke
/// the momentum (apparent mass included) is shared, then the locked body falls as one,
/// M·ẍ = W − D + ½·Mc'·ẋ². Classical Runge–Kutta at 10 µs, crossings located by bisection on a
/// step of their own.
struct ReferenceAtAltitude {
  double mp, mpist, weight, pistonWeight, n, c1, mc0, area, stroke, height, elevation, offset, ground;
  GasLaw gas;
  double rho(double h) const { return standardAtmosphere(elevation + h, offset).density / ground; }
  double rhoSlope(double h) const { return (rho(h + 1e-3) - rho(h - 1e-3)) / 2e-3; }
  double ambient(double h) const { return standardAtmosphere(elevation + h, offset).pressure; }
  // x = {yp, y, ẏp, ẏ} retracting, or {x (drop since the lock), unused, v (down), unused} locked.
  using State = std::array<double, 4>;
  State rates(const State& x, bool locked, double lockDrop, double lockCanopyHeight) const {
    if (locked) {
      const double h = lockCanopyHeight - (x[0] - lockDrop), v = x[2];
      const double mass = mp + mpist + mc0 * rho(h);
      return {v, 0, (weight - c1 * rho(h) * v * std::abs(v) + 0.5 * mc0 * rhoSlope(h) * v * v) / mass, 0};
    }
    const double yc = n * x[1] - x[0], vc = n * x[3] - x[2];
    const double h = height + 8.0 - yc, mc = mc0 * rho(h), drag = c1 * rho(h) * vc * std::abs(vc);
    const double force = gas.force(x[1]) + area * (ambient(0) - ambient(height + x[0]));
    const double extra = 0.5 * mc0 * rhoSlope(h) * vc * vc;
    const double q0 = -(weight - pistonWeight) - pistonWeight + drag - extra, q1 = force - pistonWeight - n * drag + n * extra;
    const double m00 = mp + mpist + mc, m01 = mpist - n * mc, m11 = mpist + n * n * mc, det = m00 * m11 - m01 * m01;
    return {x[2], x[3], (m11 * q0 - m01 * q1) / det, (m00 * q1 - m01 * q0) / det};
  }
  State step(const State& x, double dt, bool locked, double lockDrop, double lockCanopy) const {
    const auto add = [](const State& a, const State& b, double f) {
      return State{a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2], a[3] + f * b[3]};
    };
    const State k1 = rates(x, locked, lockDrop, lockCanopy), k2 = rates(add(x, k1, dt / 2), locked, lockDrop, lockCanopy);
    const State k3 = rates(add(x, k2, dt / 2), locked, lockDrop, lockCanopy), k4 = rates(add(x, k3, dt), locked, lockDrop, lockCanopy);
    State next;
    for (int i = 0; i < 4; ++i) next[i] = x[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return next;
  }
  struct Answer {
    double strokeTime = -1, impactTime = -1, impactSpeed = -1;
    std::vector<std::pair<double, State>> retracting;  // every millisecond
  };
  Answer solve() const {
    Answer answer;
    const double dt = 1e-5, vt = std::sqrt(weight / (c1 * rho(height + 8.0)));
    State x{0, 0, -vt, 0};
    double t = 0;
    bool locked = false;
    double lockDrop = 0, lockCanopy = 0;
    for (long k = 0; k < 400000; ++k) {
      if (!locked && k % 100 == 0) answer.retracting.push_back({t, x});
      State next = step(x, dt, locked, lockDrop, lockCanopy);
      const auto crossing = [&](auto past) {  // the step's fraction where `past` first holds
        double lo = 0, hi = dt;
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          (past(step(x, mid, locked, lockDrop, lockCanopy)) ? hi : lo) = mid;
        }
        return hi;
      };
      const auto onGround = [&](const State& s) { return locked ? height - s[0] <= 0 : height + s[0] <= 0; };
      if (onGround(next)) {
        const double tau = crossing(onGround);
        const State at = step(x, tau, locked, lockDrop, lockCanopy);
        answer.impactTime = t + tau;
        answer.impactSpeed = locked ? at[2] : -at[2];
        return answer;
      }
      if (!locked && next[1] >= stroke) {
        const double tau = crossing([&](const State& s) { return s[1] >= stroke; });
        const State at = step(x, tau, locked, lockDrop, lockCanopy);
        const double vc = n * at[3] - at[2], h = height + 8.0 - (n * at[1] - at[0]), mc = mc0 * rho(h);
        const double up = (mp * at[2] + mpist * (at[2] + at[3]) - mc * vc) / (mp + mpist + mc);
        answer.strokeTime = t + tau;
        locked = true;
        lockDrop = -at[0];
        lockCanopy = h;
        x = {lockDrop, 0, -up, 0};
        t += tau;
        continue;
      }
      x = next;
      t += dt;
    }
    return answer;
  }
};

ReferenceAtAltitude referenceFor(const Scenario& s) {
  const ThreeMassSystem system(s);
  const environment::AirState ground = standardAtmosphere(s.environment.dropZoneElevation, s.environment.temperatureOffset);
  return ReferenceAtAltitude{system.payloadMass(), system.pistonMass(), system.suspendedWeight(), system.pistonWeight(),
                             static_cast<double>(system.mechanicalAdvantage()), system.parachute().dragConstant(),
                             system.parachute().apparentMass(), system.gas().pistonArea(), system.stroke(),
                             *s.simulation.activationHeight, s.environment.dropZoneElevation, s.environment.temperatureOffset,
                             ground.density, system.gas()};
}

SimbodySettings tightRows() {
  SimbodySettings tight;
  tight.accuracy = 1e-12;
  return tight;
}

TEST(DensityAltitude, TheDropIsItsEquationsSolvedApartThroughRetractionLockAndTouchdown) {
  // Fired at 40 ft the piston locks first; at 12 ft the payload lands while it retracts.
  for (const double feet : {40.0, 12.0}) {
    const Scenario s = tustinAtAltitude("altitude", feet);
    const ReferenceAtAltitude::Answer reference = referenceFor(s).solve();
    const RunResult run = runEngine(Engine::Simbody, s, tightRows());
    const RunResult held = runEngine(Engine::Simbody, tustinAtAltitude("drop_zone", feet), tightRows());
    ASSERT_TRUE(run.impact && held.impact && reference.impactTime > 0) << feet;
    EXPECT_EQ(run.lock.has_value(), reference.strokeTime > 0) << feet;
    EXPECT_NEAR(run.impact->speed / reference.impactSpeed, 1.0, 1e-8) << feet << " ft";
    EXPECT_NEAR(run.impact->time, reference.impactTime, 1e-8) << feet << " ft";
    if (run.lock) {
      EXPECT_NEAR(run.lock->time, reference.strokeTime, 1e-8) << feet << " ft";
    }
    // Decisive: the density held at the drop zone lands 3e-5 (after the lock) to 2e-3 apart.
    EXPECT_GT(std::abs(held.impact->speed / reference.impactSpeed - 1.0), 1e-5) << feet << " ft";
    // Row by row through the retraction, every millisecond.
    std::size_t compared = 0;
    for (const Station& row : run.history)
      for (const auto& [time, x] : reference.retracting)
        if (std::abs(row.time - time) < 1e-12 && !row.pistonLocked && row.time < run.impact->time) {
          EXPECT_NEAR(row.motion.payloadDisplacement, x[0], 1e-9) << time;
          EXPECT_NEAR(row.motion.pistonDisplacement, x[1], 1e-9) << time;
          EXPECT_NEAR(row.motion.payloadVelocity, x[2], 1e-7) << time;
          EXPECT_NEAR(row.motion.pistonVelocity, x[3], 1e-7) << time;
          ++compared;
        }
    EXPECT_GT(compared, 100u) << feet;
  }
}

TEST(DensityAltitude, TheAnalyticAdaptiveSchemeIsTheSameDropOnBothEnginesAndSolvedApart) {
  for (const double feet : {40.0, 12.0}) {
    const Scenario s = tustinAtAltitude("altitude", feet);
    const ReferenceAtAltitude::Answer reference = referenceFor(s).solve();
    const RunResult analytic = runEngine(Engine::Analytic, s), multibody = runEngine(Engine::Simbody, s, tightRows());
    ASSERT_TRUE(analytic.impact && multibody.impact) << feet;
    EXPECT_EQ(analytic.lock.has_value(), reference.strokeTime > 0) << feet;
    EXPECT_NEAR(analytic.impact->speed / reference.impactSpeed, 1.0, 1e-7) << feet << " ft";
    EXPECT_NEAR(analytic.impact->time, reference.impactTime, 1e-7) << feet << " ft";
    EXPECT_NEAR(analytic.impact->speed / multibody.impact->speed, 1.0, 1e-7) << feet << " ft";
    EXPECT_NEAR(analytic.terminalVelocity / multibody.terminalVelocity, 1.0, 1e-12) << feet << " ft";
    if (analytic.lock) {
      EXPECT_NEAR(analytic.lock->time, reference.strokeTime, 1e-7) << feet << " ft";
    }
    double worst = 0;
    for (const Station& row : analytic.history) worst = std::max(worst, std::abs(row.energyResidual));
    EXPECT_LT(worst, 1e-9 * analytic.history.back().gasWork) << feet << " ft";
  }
  // With the retractor's friction (it follows the gas force, the ambient's correction included).
  for (const double feet : {40.0, 12.0}) {
    Scenario rubbing = tustinAtAltitude("altitude", feet);
    rubbing.retractor.sealFriction = 20;      // N
    rubbing.retractor.sheaveEfficiency = 0.95;
    const RunResult a = runEngine(Engine::Analytic, rubbing), b = runEngine(Engine::Simbody, rubbing, tightRows());
    ASSERT_TRUE(a.impact && b.impact) << feet;
    EXPECT_NEAR(a.impact->speed / b.impact->speed, 1.0, 1e-7) << feet << " ft";
    double worst = 0;
    for (const Station& row : a.history) worst = std::max(worst, std::abs(row.energyResidual));
    EXPECT_LT(worst, 1e-9 * a.history.back().gasWork) << feet << " ft, with friction";
  }
  // A charge too weak to lift the piston: the system falls as one from the start, on both.
  Scenario weak = tustinAtAltitude("altitude", 20);
  weak.retractor.initialGaugePressure = 1000;  // Pa
  const RunResult a = runEngine(Engine::Analytic, weak), b = runEngine(Engine::Simbody, weak, tightRows());
  ASSERT_TRUE(a.stall && a.impact && b.impact);
  EXPECT_NEAR(a.impact->speed / b.impact->speed, 1.0, 1e-7);
  EXPECT_NEAR(a.impact->time, b.impact->time, 1e-7);
}

TEST(DensityAltitude, TheLedgerClosesWithTheAirCarriedAsKineticEnergy) {
  for (const char* model : {"", "prsls-planar.urdf"}) {
    Scenario s = tustinAtAltitude("altitude", 40);
    if (*model) s.modelFile = test::sourcePath(std::string("models/") + model);
    const RunResult run = runEngine(Engine::Simbody, s, tightRows());
    ASSERT_TRUE(run.lock && run.impact) << model;
    double worst = 0;
    for (const Station& row : run.history) worst = std::max(worst, std::abs(row.energyResidual));
    // As closely as with the density held (rows between long steps near the lock and the
    // ground: a few µJ of a 2 kJ ledger at this accuracy).
    EXPECT_LT(worst, 1e-8 * run.history.back().gasWork) << model;
  }
}

TEST(DensityAltitude, ThePlanarModelInStillAirIsTheOneDimensionalRun) {
  const Scenario line = tustinAtAltitude("altitude", 40);
  Scenario planar = line;
  planar.modelFile = test::sourcePath("models/prsls-planar.urdf");
  const RunResult a = runEngine(Engine::Simbody, line, tightRows()), b = runEngine(Engine::Simbody, planar, tightRows());
  ASSERT_TRUE(a.impact && b.impact);
  EXPECT_NEAR(b.impact->speed / a.impact->speed, 1.0, 1e-9);
  EXPECT_NEAR(b.impact->time, a.impact->time, 1e-9);
  EXPECT_NEAR(b.lock->payloadSpeedAfter / a.lock->payloadSpeedAfter, 1.0, 1e-9);
}

TEST(DensityAltitude, TheSteadyDescentIsTheTerminalVelocityInTheCanopysAir) {
  const Scenario s = tustinAtAltitude("altitude", 14);
  const RunResult run = runEngine(Engine::Simbody, s, tightRows());
  const double canopy = 14 * 0.3048 + 8.0;  // the bundled model's canopy above the payload
  const double ratio = standardAtmosphere(s.environment.dropZoneElevation + canopy, 10).density / s.environment.airDensity;
  EXPECT_NEAR(run.terminalVelocity, ThreeMassSystem(s).terminalVelocity() / std::sqrt(ratio), 1e-12);
  EXPECT_NEAR(-run.history.front().motion.payloadVelocity, run.terminalVelocity, 1e-12);
}

TEST(DensityAltitude, WhatCannotReadTheAirAtAltitudeIsRefusedNamingTheKey) {
  const auto refused = [](const std::string& text) {
    try {
      loadScenarioText(text, "alt.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string base = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  const std::string withoutHeight = base.substr(0, base.find("simulation:")) + "simulation:\n  max_time: 4 s\n";
  const std::string report = refused(base + "environment:\n  density: altitude\n");
  EXPECT_NE(report.find("environment.density"), std::string::npos) << report;
  EXPECT_NE(report.find("atmosphere standard"), std::string::npos) << report;
  const std::string standard = "environment:\n  atmosphere: standard\n  density: altitude\n";
  const std::string noGround = refused(withoutHeight + standard);
  EXPECT_NE(noGround.find("simulation.activation_height"), std::string::npos) << noGround;
  const std::string sensor = refused(withoutHeight + standard + "trigger:\n  sensor: probe\n  length: 14 ft\n");
  EXPECT_NE(sensor.find("trigger.sensor"), std::string::npos) << sensor;
  EXPECT_NE(refused(base + standard + "  wrong: 1\n").find("environment.wrong"), std::string::npos);
  EXPECT_NE(refused(base + "environment:\n  atmosphere: standard\n  density: sea\n").find("environment.density"), std::string::npos);
  // The analytic station schemes hold the density: they refuse and name the key, and auto runs
  // the multibody engine; the adaptive scheme reads it (auto runs it).
  Scenario s = tustinAtAltitude("altitude", 14);
  EXPECT_EQ(automaticEngine(s), Engine::Analytic);
  s.simulation.scheme = Scheme::Listing;
  try {
    runEngine(Engine::Analytic, s);
    FAIL() << "the listing scheme ran density altitude";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("environment.density"), std::string::npos) << e.what();
  }
  EXPECT_EQ(automaticEngine(s), Engine::Simbody);
  // One run past the ground stands for no other height: the design studies refuse, naming it.
  const test::Outcome o = test::runPrsls({"chart", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft-altitude.yaml"),
                                          "--from", "1800 lbf", "--to", "1800 lbf", "--step", "100 lbf", "--out",
                                          test::scratchFolder("alt-chart-").string() + "/out"});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("environment.density"), std::string::npos) << o.err;
}

TEST(DensityAltitude, AnActivationStudyRunsEachHeightFiredThere) {
  const std::string file = test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft-altitude.yaml");
  const fs::path dir = test::scratchFolder("alt-act-");
  const test::Outcome o = test::runPrsls({"activation", file, "--from", "16 ft", "--to", "20 ft", "--step", "2 ft", "--no-plots",
                                          "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(test::slurp(dir / "out/report.html").find("each height"), std::string::npos);
  std::istringstream csv(test::slurp(dir / "out/activation.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  const Scenario s = loadScenarioFile(file);
  while (std::getline(csv, line)) {
    const double inches = std::stod(line.substr(0, line.find(','))), speed = std::stod(line.substr(line.find(',') + 1));
    Scenario at = s;
    at.simulation.activationHeight = inches * 0.0254;
    SimbodySettings rowPerStep;
    rowPerStep.outputInterval = 0;  // as the study runs each height
    // The engine auto picks (the analytic adaptive scheme), and the multibody engine beside it.
    const RunResult own = runEngine(automaticEngine(s), at, rowPerStep), other = runEngine(Engine::Simbody, at);
    ASSERT_TRUE(own.impact && other.impact);
    EXPECT_NEAR(speed * 0.0254 / own.impact->speed, 1.0, 1e-12) << inches << " in";
    EXPECT_NEAR(speed * 0.0254 / other.impact->speed, 1.0, 1e-5) << inches << " in";
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

}  // namespace
}  // namespace prsls
