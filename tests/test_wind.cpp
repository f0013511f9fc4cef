// The drop zone's wind and the planar model: Dryden turbulence has its configured intensity and
// correlation, the gust and the profiles their closed forms; the planar model in still air is the
// one-dimensional model, in a uniform wind the still-air descent carried along (Galilean), with a
// swing the solution of its own equations written here apart from the engine; the ledger closes
// with the wind's work as its own channel.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "prsls/engines/run_engine.hpp"
#include "prsls/physics/locked_descent.hpp"
#include "prsls/environment/detail/wind_field.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/output/report.hpp"
#include "prsls/results/history_columns.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/util/detail/kept_results.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

using environment::WindField;
using environment::WindSpec;

constexpr double kFoot = 0.3048, kKnot = 1852.0 / 3600.0;

/// The sample autocovariance of `x` at `lag` grid points.
double autocovariance(const std::vector<double>& x, std::size_t lag) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double sum = 0;
  for (std::size_t k = 0; k + lag < x.size(); ++k) sum += (x[k] - mean) * (x[k + lag] - mean);
  return sum / static_cast<double>(x.size() - lag);
}

WindSpec drydenAt(double wind20Knots, double seed) {
  WindSpec spec;
  spec.turbulence = environment::Turbulence::Dryden;
  spec.turbulenceWind20ft = wind20Knots * kKnot;
  spec.seed = seed;
  return spec;
}

TEST(DrydenTurbulence, HasTheLowAltitudeIntensitiesAndLengths) {
  // MIL-HDBK-1797 at h = 100 ft, W20 = 30 kn: σ_w = 3 kn, σ_u = σ_w/(0.177 + 0.0823)^0.4.
  const environment::DrydenScales s = environment::drydenScales(100 * kFoot, 30 * kKnot);
  EXPECT_NEAR(s.verticalSigma, 3 * kKnot, 1e-12);
  EXPECT_NEAR(s.horizontalSigma, 3 * kKnot / std::pow(0.2593, 0.4), 1e-12);
  EXPECT_NEAR(s.verticalLength, 100 * kFoot, 1e-12);
  EXPECT_NEAR(s.horizontalLength, 100 / std::pow(0.2593, 1.2) * kFoot, 1e-9);
  // Clamped to 10..1000 ft.
  EXPECT_NEAR(environment::drydenScales(1 * kFoot, 1).verticalLength, 10 * kFoot, 1e-12);
}

TEST(DrydenTurbulence, LongSamplesHaveTheConfiguredSigmaAndCorrelation) {
  // 100 ft, a 25 ft/s descent: T_w = 4 s, T_u = 100/0.2593^1.2/25 ≈ 20.2 s; 6e4 correlation
  // times of w, 1.2e4 of u (on the fine grid, T_w/16): the sample moments' errors are below a
  // per cent for w and about one for u.
  const double descent = 25 * kFoot, height = 100 * kFoot;
  const WindField field(drydenAt(20, 11), descent, height, 0, 2.4e5);
  ASSERT_NEAR(field.gridInterval(), 4.0 / 16, 1e-9);
  const environment::DrydenScales& s = field.scales();
  const double dt = field.gridInterval();
  const std::vector<double>& u = field.horizontalTurbulence();
  const std::vector<double>& w = field.verticalTurbulence();
  const double tu = s.horizontalLength / descent, tw = s.verticalLength / descent;
  EXPECT_NEAR(std::sqrt(autocovariance(u, 0)), s.horizontalSigma, 0.03 * s.horizontalSigma);
  EXPECT_NEAR(std::sqrt(autocovariance(w, 0)), s.verticalSigma, 0.015 * s.verticalSigma);
  // R_u(T_u) = σ²/e; R_w(T_w) = σ²/(2e), R_w(2T_w) = 0 (Dryden's vertical form).
  const auto lag = [dt](double t) { return static_cast<std::size_t>(std::lround(t / dt)); };
  const double su2 = s.horizontalSigma * s.horizontalSigma, sw2 = s.verticalSigma * s.verticalSigma;
  EXPECT_NEAR(autocovariance(u, lag(tu)) / su2, std::exp(-std::round(tu / dt) * dt / tu), 0.04);
  EXPECT_NEAR(autocovariance(w, lag(tw)) / sw2, 0.5 * std::exp(-1.0), 0.015);
  EXPECT_NEAR(autocovariance(w, lag(2 * tw)) / sw2, 0.0, 0.015);
  EXPECT_NEAR(autocovariance(w, lag(0.5 * tw)) / sw2, 0.75 * std::exp(-0.5), 0.015);
}

TEST(DrydenTurbulence, SameSeedSameDrawsAndAnotherSeedOthers) {
  const WindField a(drydenAt(15, 7), 8, 30, -1, 10), b(drydenAt(15, 7), 8, 30, -1, 10), c(drydenAt(15, 8), 8, 30, -1, 10);
  EXPECT_EQ(a.horizontalTurbulence(), b.horizontalTurbulence());
  EXPECT_EQ(a.verticalTurbulence(), b.verticalTurbulence());
  EXPECT_NE(a.horizontalTurbulence(), c.horizontalTurbulence());
}

TEST(DrydenTurbulence, InterpolationIsContinuousWithItsSlope) {
  const WindField field(drydenAt(15, 3), 8, 30, 0, 20);
  const double h = 1e-6;
  for (double t = 0.013; t < 19; t += 0.37) {
    const environment::WindSample at = field.at(t, 10);
    const double slope = (field.at(t + h, 10).horizontal - field.at(t - h, 10).horizontal) / (2 * h);
    EXPECT_NEAR(at.horizontalByTime, slope, 1e-5 * (1 + std::abs(slope)));
    const double verticalSlope = (field.at(t + h, 10).vertical - field.at(t - h, 10).vertical) / (2 * h);
    EXPECT_NEAR(at.verticalByTime, verticalSlope, 1e-5 * (1 + std::abs(verticalSlope)));
  }
}

/// A field keeps its last answers (a drag element asks five times an evaluation): fields made one
/// after another in the same place (a loop's), each of another speed, each answer its own.
TEST(WindProfile, FieldsMadeWhereAnotherWasEachAnswerTheirOwnWind) {
  WindSpec spec;
  spec.referenceHeight = 10;
  spec.profile = environment::WindProfile::PowerLaw;
  for (int k = 1; k <= 6; ++k) {
    spec.speed = k;
    const WindField field(spec, 1, 10, 0, 1);
    EXPECT_NEAR(field.at(0.5, 40).horizontal, k * std::pow(4.0, 1.0 / 7.0), 1e-12) << k;
    EXPECT_NEAR(field.at(0.5, 40).horizontalByHeight, k * std::pow(4.0, 1.0 / 7.0) / 7 / 40, 1e-12) << k;
  }
}

TEST(KeptResults, AnswersFromMemoryOnlyTheSameObjectAtTheSameArguments) {
  KeptResults<double, 2> kept;
  int computed = 0;
  const auto square = [&](double x) { return [&computed, x] { ++computed; return x * x; }; };
  const std::uint64_t one = newIdentity(), other = newIdentity();
  EXPECT_NE(one, other);
  EXPECT_EQ(kept.get(one, 3, 0, square(3)), 9);
  EXPECT_EQ(kept.get(one, 3, 0, square(3)), 9);
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(kept.get(other, 3, 0, [&] { ++computed; return -1.0; }), -1);  // another object
  EXPECT_EQ(kept.get(one, 3, 0, square(3)), 9);                           // both kept
  EXPECT_EQ(computed, 2);
  EXPECT_EQ(kept.get(one, 3, 1, square(4)), 16);  // the second argument counts too
  EXPECT_EQ(computed, 3);
  EXPECT_EQ(kept.get(other, 3, 0, [&] { ++computed; return -1.0; }), -1);  // still kept
  EXPECT_EQ(computed, 3);
  EXPECT_EQ(kept.get(one, 3, 0, square(3)), 9);  // the oldest, replaced by (3, 1)
  EXPECT_EQ(computed, 4);
  const double nan = std::nan("");
  kept.get(one, nan, 0, square(1));
  kept.get(one, nan, 0, square(1));
  EXPECT_EQ(computed, 6);  // a NaN never matches
}

TEST(WindProfile, PowerAndLogLawsAndTheGustFollowTheirFormulas) {
  WindSpec spec;
  spec.speed = 10;
  spec.referenceHeight = 10;
  spec.profile = environment::WindProfile::PowerLaw;
  EXPECT_NEAR(WindField(spec, 1, 10, 0, 1).meanHorizontal(40), 10 * std::pow(4.0, 1.0 / 7.0), 1e-12);
  EXPECT_NEAR(WindField(spec, 1, 10, 0, 1).meanHorizontalSlope(40), 10 * std::pow(4.0, 1.0 / 7.0) / 7 / 40, 1e-12);
  spec.profile = environment::WindProfile::LogLaw;
  spec.roughnessLength = 0.1;
  EXPECT_NEAR(WindField(spec, 1, 10, 0, 1).meanHorizontal(40), 10 * std::log(400.0) / std::log(100.0), 1e-12);
  EXPECT_EQ(WindField(spec, 1, 10, 0, 1).meanHorizontal(0.05), 0.0);  // below z0
  spec = WindSpec{};
  spec.gust = {6, 2, 1, environment::GustAxis::Vertical};
  const WindField gust(spec, 1, 10, 0, 5);
  EXPECT_EQ(gust.at(0.99, 5).vertical, 0.0);
  EXPECT_NEAR(gust.at(2, 5).vertical, 6, 1e-12);  // mid-gust: the amplitude
  EXPECT_NEAR(gust.at(1.5, 5).vertical, 3, 1e-12);
  EXPECT_NEAR(gust.at(1.5, 5).verticalByTime, M_PI * 6 / 2, 1e-12);
  EXPECT_EQ(gust.at(3.01, 5).vertical, 0.0);
}

TEST(Units, KnotsAndDegreesAreRead) {
  EXPECT_NEAR(parseQuantity("15 kn", "k", units::Dimension::Velocity, "m/s", -1, 1e3), 15 * kKnot, 1e-12);
  EXPECT_NEAR(parseQuantity("15 kt", "k", units::Dimension::Velocity, "m/s", -1, 1e3), 15 * kKnot, 1e-12);
  EXPECT_NEAR(parseQuantity("90 deg", "a", units::Dimension::Angle, "rad", -10, 10), M_PI / 2, 1e-12);
}

/// The Tustin retractor and canopy dropped from 14 ft (consistent, adaptive), with `extra`
/// sections and the model `model` ("" the scenario's default).
Scenario tustin(const std::string& extra, const std::string& model = "", const std::string& payload = "") {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  const std::size_t at = text.find("  weight: 62.5 lbf");
  text.insert(text.find('\n', at) + 1, payload);
  if (!model.empty()) text = "model: " + test::sourcePath("models/" + model) + "\n" + text;
  return loadScenarioText(text + extra + "simulation:\n  max_time: 4 s\n  activation_height: 14 ft\n", "t.yaml", ".");
}

/// Every row of a run's history in its columns' output units.
std::vector<std::vector<double>> historyRows(const RunResult& run) {
  const std::size_t columns = historyColumns(run).size();
  std::vector<std::vector<double>> rows;
  for (const Station& station : run.history) {
    std::vector<double> row(columns);
    for (std::size_t c = 0; c < columns; ++c) row[c] = historyValue(run, station, c);
    rows.push_back(std::move(row));
  }
  return rows;
}

SimbodySettings tightSettings() {
  SimbodySettings tight;
  tight.accuracy = 1e-12;
  return tight;
}

/// The largest difference of a column between two histories of one time grid, over its range.
double worstColumnShare(const RunResult& a, const RunResult& b, const std::string& column) {
  const std::vector<std::string> names = historyColumns(a);
  const std::vector<std::vector<double>> ra = historyRows(a), rb = historyRows(b);
  const auto index = static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin());
  double low = 1e300, high = -1e300, worst = 0;
  for (std::size_t i = 0; i < std::min(ra.size(), rb.size()); ++i) {
    low = std::min(low, rb[i][index]);
    high = std::max(high, rb[i][index]);
    worst = std::max(worst, std::abs(ra[i][index] - rb[i][index]));
  }
  return high > low ? worst / (high - low) : worst;
}

TEST(PlanarModel, InStillAirWithoutSwingIsTheOneDimensionalModel) {
  const RunResult line = runEngine(Engine::Simbody, tustin("", "prsls-planar.urdf"), tightSettings());
  const RunResult vertical = runEngine(Engine::Simbody, tustin(""), tightSettings());
  ASSERT_EQ(line.history.size(), vertical.history.size());
  ASSERT_TRUE(line.impact && vertical.impact);
  EXPECT_NEAR(line.impact->speed, vertical.impact->speed, 1e-9 * vertical.impact->speed);
  EXPECT_NEAR(line.impact->time, vertical.impact->time, 1e-9);
  // Two integrations of one motion, each to 1e-12 on its own steps (the planar model's two more
  // coordinates change the error norm, so the steps): positions, works and forces agree to 1e-9
  // of their range, velocities to 2e-8, the rows' accelerations (the interpolants' second
  // derivatives, their least accurate part) to 1e-4.
  const std::vector<std::string> shared = historyColumns(vertical);
  for (const std::string& column : shared) {
    if (column == "energy_residual_inlbf" || column == "step" || column == "dt_s") continue;  // round-off; the steps' own
    const bool acceleration = column.find("_acc_") != std::string::npos;
    const bool rate = column.find("_vel_") != std::string::npos || column.find("tension") != std::string::npos ||
                      column == "parachute_force_lbf";
    EXPECT_LT(worstColumnShare(line, vertical, column), acceleration ? 1e-4 : rate ? 2e-8 : 1e-9) << column;
  }
  ASSERT_TRUE(line.drift.has_value());
  EXPECT_EQ(line.drift->horizontalSpeed, 0.0);
  EXPECT_EQ(line.drift->swingAngle, 0.0);
}

TEST(PlanarModel, InAUniformWindDescendsAsInStillAirCarriedAlongAtTheWindsSpeed) {
  const RunResult still = runEngine(Engine::Simbody, tustin("", "prsls-planar.urdf"), tightSettings());
  const RunResult windy = runEngine(Engine::Simbody, tustin("wind: {speed: 15 kn}\n"), tightSettings());
  ASSERT_EQ(windy.history.size(), still.history.size());
  for (const char* column : {"payload_disp_in", "piston_disp_in", "line_tension_lbf", "confluence_disp_in"})
    EXPECT_LT(worstColumnShare(windy, still, column), 1e-9) << column;
  const std::vector<std::string> names = historyColumns(windy);
  const auto at = [&](const char* name) { return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()); };
  const double wind = 15 * kKnot / 0.0254;  // in/s
  for (const std::vector<double>& row : historyRows(windy)) {
    EXPECT_NEAR(row[at("payload_horizontal_velocity_in_s")], wind, 1e-9 * wind);
    EXPECT_NEAR(row[at("swing_angle_deg")], 0.0, 1e-9);
    EXPECT_NEAR(row[at("payload_drift_in")], wind * row[at("time_s")], 1e-8 * wind);
  }
  ASSERT_TRUE(windy.drift.has_value());
  EXPECT_NEAR(windy.drift->horizontalSpeed, 15 * kKnot, 1e-9);
}

/// The planar reference configuration's equations written apart from the engine, in minimal
/// coordinates q = (x_p, z_p, y, θ): payload at (x_p, z_p), piston at (x_p, z_p + y) (its
/// cylinder upright on the payload), canopy at the payload plus ℓ·(sin θ, cos θ), ℓ = ℓ0 − N·y.
/// M(q)·q̈ = Q − Σ m·Jᵀ·(J̇·q̇), with the gas on y, the weights, and the canopy's drag −C·|v|·v
/// in still air; classical Runge–Kutta at a fixed small step.
struct PlanarReference {
  double payloadMass, pistonMass, canopyMass, gravity, dragConstant, length0;
  int n;
  const GasLaw* gas;

  Eigen::Vector4d acceleration(const Eigen::Vector4d& q, const Eigen::Vector4d& u) const {
    const double y = q[2], theta = q[3], yDot = u[2], thetaDot = u[3];
    const double l = length0 - n * y, s = std::sin(theta), c = std::cos(theta);
    Eigen::Matrix<double, 2, 4> jp, jy, jc;
    jp << 1, 0, 0, 0, 0, 1, 0, 0;
    jy << 1, 0, 0, 0, 0, 1, 1, 0;
    jc << 1, 0, -n * s, l * c, 0, 1, -n * c, -l * s;
    const Eigen::Vector2d canopyBias(-2 * n * yDot * thetaDot * c - l * thetaDot * thetaDot * s,
                                     2 * n * yDot * thetaDot * s - l * thetaDot * thetaDot * c);
    const Eigen::Matrix4d mass = payloadMass * jp.transpose() * jp + pistonMass * jy.transpose() * jy +
                                 canopyMass * jc.transpose() * jc;
    const Eigen::Vector2d canopyVelocity = jc * u;
    const Eigen::Vector2d drag = -dragConstant * canopyVelocity.norm() * canopyVelocity;
    Eigen::Vector4d force = jp.transpose() * Eigen::Vector2d(0, -payloadMass * gravity) +
                            jy.transpose() * Eigen::Vector2d(0, -pistonMass * gravity) + jc.transpose() * drag;
    force[2] += gas->force(y);
    force -= canopyMass * jc.transpose() * canopyBias;
    return mass.ldlt().solve(force);
  }
};

TEST(PlanarModel, ASwingingReferenceConfigurationMatchesItsEquationsSolvedApart) {
  const Scenario s = tustin("", "", "  initial_swing_angle: 12 deg\n  initial_swing_rate: -20 deg/s\n");
  const ThreeMassSystem physics(s);
  const RunResult run = runEngine(Engine::Simbody, s, tightSettings());
  ASSERT_TRUE(run.impact.has_value());
  const PlanarReference reference{physics.payloadMass(), physics.pistonMass(), physics.parachute().apparentMass(),
                                  physics.gravity(), physics.parachute().dragConstant(), 8.0, physics.mechanicalAdvantage(),
                                  &physics.gas()};
  const double vt = physics.terminalVelocity(), theta0 = 12 * M_PI / 180, rate0 = -20 * M_PI / 180;
  Eigen::Vector4d q(0, 0, 0, theta0), u(0, -vt, 0, rate0);
  const std::vector<std::string> names = historyColumns(run);
  const auto at = [&](const char* name) { return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()); };
  const double dt = 2e-6;
  double t = 0;
  int compared = 0;
  for (const std::vector<double>& row : historyRows(run)) {
    const double time = row[at("time_s")];
    if (row[at("piston_disp_in")] >= 23.9 || time > run.impact->time - 1e-3) break;  // before the lock and the ground
    while (t < time - 1e-12) {
      const double h = std::min(dt, time - t);
      const Eigen::Vector4d a1 = reference.acceleration(q, u);
      const Eigen::Vector4d a2 = reference.acceleration(q + 0.5 * h * u, u + 0.5 * h * a1);
      const Eigen::Vector4d a3 = reference.acceleration(q + 0.5 * h * (u + 0.5 * h * a1), u + 0.5 * h * a2);
      const Eigen::Vector4d a4 = reference.acceleration(q + h * (u + 0.5 * h * a2), u + h * a3);
      q += h * u + h * h / 6 * (a1 + a2 + a3);
      u += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      t += h;
    }
    EXPECT_NEAR(row[at("payload_disp_in")] * 0.0254, q[1], 1e-8 * (1 + std::abs(q[1]))) << time;
    EXPECT_NEAR(row[at("piston_disp_in")] * 0.0254, q[2], 1e-8) << time;
    EXPECT_NEAR(row[at("swing_angle_deg")] * M_PI / 180, q[3], 1e-8) << time;
    EXPECT_NEAR(row[at("payload_drift_in")] * 0.0254, q[0], 1e-8) << time;
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

/// A scenario whose piston rests on its bottom stop throughout (a charge too weak to lift the
/// line's N·T): the line's length is fixed, and the planar model is two masses on a rod.
Scenario fixedLineSwinging(double swingDegrees) {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  text.replace(text.find("220 psi"), 7, "1 psi");
  const std::size_t at = text.find("  weight: 62.5 lbf");
  text.insert(text.find('\n', at) + 1, "  initial_swing_angle: " + std::to_string(swingDegrees) + " deg\n");
  return loadScenarioText(text + "simulation:\n  max_time: 6 s\n", "t.yaml", ".");
}

TEST(PlanarModel, ASmallSwingAtAFixedLineLengthIsTheLinearisedTwoMassSystemsDampedMode) {
  // docs/theory.md §10: about the steady descent at V, the payload (m_p, no drag) and the canopy
  // (m_c, its air) on a line of length ℓ at tension T0 = W_p: m_p·ẍ_p = k·(x_c − x_p),
  // m_c·ẍ_c = −k·(x_c − x_p) − b·ẋ_c, k = T0/ℓ, b = C1·V (the drag's lateral derivative).
  const Scenario s = fixedLineSwinging(0.5);
  const ThreeMassSystem physics(s);
  const RunResult run = runEngine(Engine::Simbody, s, tightSettings());
  const double mp = physics.payloadMass() + physics.pistonMass(), mc = physics.parachute().apparentMass();
  const double length = 8.0, vt = physics.terminalVelocity();
  const double k = physics.suspendedWeight() / length, b = physics.parachute().dragConstant() * vt;
  Eigen::Matrix4d a;
  a << 0, 0, 1, 0,  //
      0, 0, 0, 1,   //
      -k / mp, k / mp, 0, 0, k / mc, -k / mc, 0, -b / mc;
  const double theta0 = 0.5 * M_PI / 180;
  const Eigen::Vector4d x0(0, length * std::sin(theta0), 0, 0);
  // The damped mode's eigenvalue, and the linear solution x(t) = e^(At)·x0 through it.
  const Eigen::EigenSolver<Eigen::Matrix4d> modes(a);
  const Eigen::Matrix4cd v = modes.eigenvectors();
  const Eigen::Vector4cd c = v.colPivHouseholderQr().solve(x0.cast<std::complex<double>>());
  int oscillating = 0;
  for (int i = 0; i < 4; ++i) oscillating += std::abs(modes.eigenvalues()[i].imag()) > 1e-9;
  ASSERT_EQ(oscillating, 2);  // the swing: a damped complex pair
  // docs/theory.md's roots of m_p·m_c·s³ + m_p·b·s² + k·(m_p + m_c)·s + k·b for Tustin.
  for (int i = 0; i < 4; ++i)
    if (modes.eigenvalues()[i].imag() > 1e-9) {
      EXPECT_NEAR(modes.eigenvalues()[i].real(), -0.31481, 1e-4);
      EXPECT_NEAR(modes.eigenvalues()[i].imag(), 1.35567, 1e-4);
    }
  const std::vector<std::string> names = historyColumns(run);
  const auto column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "swing_angle_deg") - names.begin());
  const auto time = static_cast<std::size_t>(std::find(names.begin(), names.end(), "time_s") - names.begin());
  double worst = 0;
  bool crossed = false;
  for (const std::vector<double>& row : historyRows(run)) {
    const double t = row[time];
    Eigen::Vector4cd x = Eigen::Vector4cd::Zero();
    for (int i = 0; i < 4; ++i) x += c[i] * std::exp(modes.eigenvalues()[i] * t) * v.col(i);
    const double linear = (x[1].real() - x[0].real()) / length;
    worst = std::max(worst, std::abs(row[column] * M_PI / 180 - linear));
    crossed = crossed || linear < 0;
  }
  EXPECT_TRUE(crossed);  // it swings through the vertical, as the eigenvalue's imaginary part says
  EXPECT_EQ(run.history.back().motion.pistonDisplacement, 0.0);
  // Second-order terms (the swing's own θ², the tension's change with it) at 0.5°: below 1e-4 of θ0
  // (1.3e-5 measured).
  EXPECT_LT(worst, 1e-4 * theta0);
}

TEST(PlanarModel, TheLedgerClosesWithTheWindsWorkAsItsOwnChannel) {
  SimbodySettings settings;
  settings.accuracy = 1e-10;
  const RunResult run = runEngine(
      Engine::Simbody,
      tustin("wind:\n  speed: 15 kn\n  profile: power_law\n  turbulence: dryden\n  turbulence_wind_20ft: 15 kn\n"
             "  gust: {amplitude: 10 ft/s, duration: 0.5 s, start_time: 0.2 s}\n",
             "", "  drag_area: 4 ft^2\n"),
      settings);
  const Summary summary = summarize(run);
  EXPECT_LT(summary.energyResidualShare, 1e-7);
  const std::vector<std::string> names = historyColumns(run);
  const auto wind = std::find(names.begin(), names.end(), "wind_work_inlbf");
  ASSERT_NE(wind, names.end());
  EXPECT_GT(std::abs(historyRows(run).back()[static_cast<std::size_t>(wind - names.begin())]), 1.0);  // in·lbf: it worked
}

TEST(PlanarModel, TipOverMarginFollowsItsFormulaAtTouchdown) {
  const Scenario s = tustin("wind: {speed: 10 kn}\n", "", "  base_half_width: 1 ft\n  cg_height: 1.5 ft\n  inertia: 2 slug*ft^2\n");
  const RunResult run = runEngine(Engine::Simbody, s, tightSettings());
  ASSERT_TRUE(run.drift && run.drift->tipOverMargin);
  const ThreeMassSystem physics(s);
  const double m = physics.payloadMass() + physics.pistonMass(), b = kFoot, h = 1.5 * kFoot;
  const double inertia = 2 * 14.593902937206364 * kFoot * kFoot;
  const double edge = inertia + m * (b * b + h * h), omega = m * 10 * kKnot * h / edge;
  EXPECT_NEAR(*run.drift->tipOverMargin, physics.suspendedWeight() * (std::hypot(b, h) - h) - 0.5 * edge * omega * omega, 1e-9);
  // The report's headline says it in words.
  const Headline headline = runHeadline(summarize(run));
  const auto said = std::find_if(headline.numbers.begin(), headline.numbers.end(),
                                 [](const HeadlineNumber& n) { return n.label == "tip-over"; });
  ASSERT_NE(said, headline.numbers.end());
  EXPECT_EQ(said->value.rfind(*run.drift->tipOverMargin < 0 ? "tips over" : "stays upright", 0), 0u) << said->value;
}

TEST(VerticalWind, ASteadyUpdraftCarriesTheStillAirMotionUpOnTheOneDimensionalModel) {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  const std::string simulation = "simulation:\n  max_time: 1.2 s\n";
  const RunResult still = runEngine(Engine::Simbody, loadScenarioText(text + simulation, "t.yaml", "."), tightSettings());
  const RunResult updraft =
      runEngine(Engine::Simbody, loadScenarioText(text + "wind: {vertical: 4 ft/s}\n" + simulation, "t.yaml", "."), tightSettings());
  ASSERT_EQ(still.history.size(), updraft.history.size());
  const double w = 4 * kFoot;
  double worst = 0;
  for (std::size_t i = 0; i < still.history.size(); ++i) {
    const ThreeMassMotion &a = still.history[i].motion, &b = updraft.history[i].motion;
    const double t = still.history[i].time;
    worst = std::max({worst, std::abs(b.payloadVelocity - (a.payloadVelocity + w)), std::abs(b.confluenceVelocity - (a.confluenceVelocity - w)),
                      std::abs(b.payloadDisplacement - (a.payloadDisplacement + w * t)), std::abs(b.pistonDisplacement - a.pistonDisplacement),
                      std::abs(updraft.history[i].lineTension - still.history[i].lineTension) / 500,
                      std::abs(updraft.history[i].parachuteForce - still.history[i].parachuteForce) / 500});
  }
  // m, m/s (speeds of 8 m/s), and the tension and the canopy's drag (on its speed through the air)
  // over their 500 N: two integrations at 1e-12 on their
  // own steps (the wind's ledger channel is one more state in the error norm).
  EXPECT_LT(worst, 2e-8);
  // The trigger's steady descent over the ground is the airspeed less the updraft.
  const Scenario probe = loadScenarioText(text + "wind: {vertical: 4 ft/s}\ntrigger:\n  sensor: probe\n  length: 14 ft\n"
                                                 "  firing_delay: 50 ms\n" + simulation, "t.yaml", ".");
  const double vt = ThreeMassSystem(probe).terminalVelocity();
  EXPECT_NEAR(fireTrigger(probe, vt).openingHeight, 14 * kFoot - (vt - w) * 0.050, 1e-12);
}

TEST(PlanarModel, AProbeOnASwungLineReachesItsLengthTimesTheSwingsCosine) {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  text.insert(text.find('\n', text.find("  weight: 62.5 lbf")) + 1, "  initial_swing_angle: 25 deg\n");
  const Scenario s = loadScenarioText(text + "trigger:\n  sensor: probe\n  length: 14 ft\n  firing_delay: 20 ms\n"
                                                 "simulation:\n  max_time: 4 s\n",
                                      "t.yaml", ".");
  const double vt = ThreeMassSystem(s).terminalVelocity();
  const TriggerFiring firing = fireTrigger(s, vt);
  EXPECT_NEAR(firing.reading, 14 * kFoot * std::cos(25 * M_PI / 180), 1e-12);
  EXPECT_NEAR(firing.openingHeight, 14 * kFoot * std::cos(25 * M_PI / 180) - vt * 0.020, 1e-9);
  // The planar run opens the valve there, the line swung, and lands from it.
  const RunResult run = runEngine(Engine::Simbody, s, tightSettings());
  ASSERT_TRUE(run.trigger && run.impact);
  EXPECT_NEAR(run.trigger->openingHeight, firing.openingHeight, 1e-12);
  EXPECT_NEAR(-run.history.back().motion.payloadDisplacement, firing.openingHeight, 1e-9);
}

/// A sweep.csv read into cells: its header and its rows (no cell holds a comma).
struct SweepCells {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const char* name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

SweepCells sweepCells(const std::filesystem::path& file) {
  SweepCells table;
  std::istringstream csv(test::slurp(file));
  std::string line;
  std::getline(csv, line);
  for (std::istringstream cells(line); std::getline(cells, line, ',');) table.header.push_back(line);
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::istringstream in(line); std::getline(in, line, ',');) cells.push_back(line);
    table.rows.push_back(cells);
  }
  return table;
}

TEST(WindSweep, EachCaseDriftsAndSweepJsonCountsTheTipOversItsRowsShow) {
  const std::filesystem::path dir = test::scratchFolder("wind-sweep-");
  {
    std::ofstream sweep(dir / "sweep.yaml");
    sweep << "base: " << test::sourcePath("assets/scenarios/tustin-1994-04-20-wind.yaml") << "\n"
          << "grid:\n  wind.seed: {from: 1, to: 6, steps: 6}\n"
          << "monte_carlo:\n  samples: 1\n  seed: 2\n  vary:\n    wind.speed: {uniform: [0 kn, 20 kn]}\n";
  }
  const test::Outcome o = test::runPrsls({"sweep", (dir / "sweep.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const SweepCells table = sweepCells(dir / "out/sweep.csv");
  const auto column = [&](const char* name) { return table.column(name); };
  ASSERT_LT(column("tips_over"), table.header.size());
  ASSERT_LT(column("impact_horizontal_speed_ft_s"), table.header.size());
  long rows = 0, tipped = 0;
  for (const std::vector<std::string>& cells : table.rows) {
    ++rows;
    tipped += cells[column("tips_over")] == "true";
    // Each case's horizontal touchdown speed is its own (a wind of its own): a number in every row.
    EXPECT_FALSE(cells[column("impact_horizontal_speed_ft_s")].empty());
    // Its sheared, turbulent wind depends on where the ground is: no other height is read off it.
    EXPECT_TRUE(cells[column("optimal_activation_height_in")].empty());
  }
  EXPECT_EQ(rows, 6);
  const std::string json = test::slurp(dir / "out/sweep.json");
  EXPECT_NE(json.find("\"tipped_over\": " + std::to_string(tipped)), std::string::npos) << json;
  EXPECT_NE(json.find("\"judged\": 6"), std::string::npos);
}

TEST(WindAndHeights, AWindThatDependsOnTheGroundRefusesEveryStudyThatReadsHeightsOffOneRun) {
  // Found by hand: `prsls activation` on the shipped wind scenario put its ground 1e9 m below
  // the drop (a run past any ground), where the power law blows at 14 times its 33 ft speed,
  // and answered with a firing height. It now runs each height (below); the design studies refuse.
  const std::string wind = test::sourcePath("assets/scenarios/tustin-1994-04-20-wind.yaml");
  const std::filesystem::path dir = test::scratchFolder("wind-heights-");
  const std::vector<std::vector<std::string>> commands = {
      {"chart", wind, "--vary", "payload.weight", "--from", "50 lbf", "--to", "70 lbf", "--step", "10 lbf", "--out", (dir / "c").string()},
      {"design", wind, "--target-speed", "10 ft/s", "--out", (dir / "d").string()}};
  for (const std::vector<std::string>& command : commands) {
    const test::Outcome o = test::runPrsls(command);
    EXPECT_EQ(o.code, 2) << command[0] << ": " << o.err;
    EXPECT_NE(o.err.find("wind.profile"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("cannot stand for every activation height"), std::string::npos) << o.err;
    EXPECT_FALSE(std::filesystem::exists(command.back())) << command[0];  // nothing written
  }
  // Turbulence alone (a uniform profile) names its own key.
  try {
    requireAirIndependentOfGround(tustin("wind: {speed: 10 kn, turbulence: dryden, turbulence_wind_20ft: 10 kn}\n"),
                                  "an activation study");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.turbulence"), std::string::npos) << e.what();
  }
}

TEST(WindAndHeights, ASensorFiresInAShearedWindAndTheStudiesPointAtASweepOfItsSeed) {
  // Found by hand: a sensor's scenario in a power-law wind was refused by `prsls run` itself
  // ("expected simulation.activation_height (or a trigger) to place it"): the trigger's steady
  // descent was asked of a model built before the firing placed the ground.
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20-wind.yaml"));
  text.replace(text.find("  activation_height: 14 ft\n"), 27, "");
  text.replace(text.find("simulation:"), 11,
               "trigger:\n  sensor: altimeter\n  threshold: 14 ft\n  noise: 0.5 ft\n  latency: 30 ms\n  seed: 3\nsimulation:");
  const Scenario s = loadScenarioText(text, test::sourcePath("assets/scenarios/wind-altimeter.yaml"),
                                      test::sourcePath("assets/scenarios"));
  const RunResult run = runEngine(Engine::Simbody, s);
  ASSERT_TRUE(run.trigger && run.trigger->fired && run.impact);
  EXPECT_NEAR(run.trigger->openingHeight, fireTrigger(s, run.terminalVelocity).openingHeight, 1e-12);
  ASSERT_TRUE(run.drift.has_value());
  EXPECT_GT(run.drift->horizontalSpeed, 10 * kFoot);  // it drifts with the wind
  // The refusal of a study points at the sweep that runs each draw.
  try {
    requireAirIndependentOfGround(s, "an activation study");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trigger.seed"), std::string::npos) << e.what();
  }
}

TEST(WindAndHeights, AnActivationStudyInAShearedWindRunsEachHeightAndEachTriggerDraw) {
  // The rule: where wind matters, the per-draw runs are the answer.
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20-wind-altimeter.yaml");
  const std::filesystem::path dir = test::scratchFolder("wind-each-");
  const test::Outcome o = test::runPrsls({"activation", file, "--from", "13 ft", "--to", "14 ft", "--step", "1 ft",
                                          "--trigger-draws", "3", "--no-plots", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const Scenario s = loadScenarioFile(file);
  SimbodySettings rowPerStep;
  rowPerStep.outputInterval = 0;  // as a study runs each height
  const auto firedAt = [&](double height) {
    Scenario at = s;
    at.trigger = Scenario::Trigger{};
    at.simulation.activationHeight = height;
    return runEngine(Engine::Simbody, at, rowPerStep);
  };
  // Each grid height: the run fired there.
  std::istringstream grid(test::slurp(dir / "out/activation.csv"));
  std::string line;
  std::getline(grid, line);
  int heights = 0;
  while (std::getline(grid, line)) {
    const double speed = std::stod(line.substr(line.find(',') + 1));
    // The grid's own height, to the bit: 13 ft + k·(1 ft), as the study makes it.
    const RunResult own = firedAt(13 * kFoot + heights * kFoot);
    ASSERT_TRUE(own.impact) << heights;
    EXPECT_NEAR(speed * 0.0254 / own.impact->speed, 1.0, 1e-12) << line;
    ++heights;
  }
  EXPECT_EQ(heights, 2);
  // Each threshold's mean impact: its draws fired one by one, each run in its own wind.
  std::istringstream trigger(test::slurp(dir / "out/trigger.csv"));
  std::getline(trigger, line);
  int settings = 0;
  while (std::getline(trigger, line)) {
    std::vector<double> cells;
    for (std::istringstream in(line); std::getline(in, line, ',');) cells.push_back(std::stod(line));
    Scenario trial = s;
    trial.trigger.threshold = cells[0] * kFoot;
    const double airspeed = runEngine(Engine::Simbody, s).terminalVelocity;
    double sum = 0;
    for (std::uint64_t d = 0; d < 3; ++d) {
      const TriggerFiring firing = fireTrigger(trial, airspeed, d);
      ASSERT_TRUE(firing.fired);
      const RunResult own = firedAt(firing.openingHeight);
      ASSERT_TRUE(own.impact);
      sum += own.impact->speed;
    }
    EXPECT_NEAR(cells[4] * kFoot / (sum / 3), 1.0, 1e-12) << cells[0] << " ft";
    ++settings;
  }
  EXPECT_EQ(settings, 2);
}

TEST(WindAndHeights, InAUniformSteadyWindOneRunPastTheGroundStandsForEveryHeight) {
  // The air is the same at every height and the drift before valve opening steady: the impact
  // at H read off one run past the ground is the run fired at H, on the planar model.
  const Scenario s = tustin("wind: {speed: 12 kn, gust: {amplitude: 6 ft/s, duration: 0.6 s, start_time: 0.3 s}}\n");
  requireAirIndependentOfGround(s, "an activation study");
  const RunResult past = runEngine(Engine::Simbody, pastAnyGround(s), tightSettings());
  const ImpactCurve curve(past);
  for (const double feet : {9.0, 14.0, 19.0}) {
    Scenario at = s;
    at.simulation.activationHeight = feet * kFoot;
    const RunResult own = runEngine(Engine::Simbody, at, tightSettings());
    const std::optional<ImpactPoint> read = curve.at(feet * kFoot);
    ASSERT_TRUE(read && own.impact) << feet;
    EXPECT_NEAR(read->speed / own.impact->speed, 1.0, 1e-6) << feet << " ft";
  }
}

TEST(WindSweep, ACaseInAWindThatDependsOnTheGroundIsThatCasesOwnRun) {
  // Found by a check of a sweep row against `prsls run`: a sweep case in the shipped sheared,
  // turbulent wind was forked from a run past a ground 1e9 m below, so it flew through that
  // ground's wind (9.3 ft/s at touchdown where its own run lands at 13.0, fired by the altimeter;
  // 7.7 against 10.1 at 14 ft) and the shipped Monte Carlo counted those.
  for (const char* file : {"tustin-1994-04-20-wind.yaml", "tustin-1994-04-20-wind-altimeter.yaml"}) {
    const Scenario s = loadScenarioFile(test::sourcePath(std::string("assets/scenarios/") + file));
    const CaseRuns runs = caseRuns(Engine::Simbody, s);
    const RunResult own = caseRun(Engine::Simbody, s);
    ASSERT_TRUE(runs.ownRun().impact && own.impact) << file;
    EXPECT_NEAR(runs.ownRun().impact->speed / own.impact->speed, 1.0, 1e-12) << file;
    EXPECT_NEAR(runs.ownRun().impact->time, own.impact->time, 1e-12) << file;
  }
  // Nor does the library hand out a run past the ground for such air.
  EXPECT_THROW(runToGroundAndPast(Engine::Simbody, tustin("wind: {speed: 10 kn, profile: power_law}\n")), InputError);
}

TEST(WindSweep, TheShippedAltimeterMonteCarloFiresEachDrawInItsOwnWind) {
  const std::filesystem::path dir = test::scratchFolder("wind-altimeter-");
  const test::Outcome o = test::runPrsls(
      {"sweep", test::sourcePath("assets/sweeps/tustin-wind-altimeter-monte-carlo.yaml"), "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const SweepCells table = sweepCells(dir / "out/sweep.csv");
  const std::size_t impact = table.column("impact_speed_in_s"), windSeed = table.column("wind.seed [-]");
  ASSERT_LT(impact, table.header.size());
  std::map<std::string, std::vector<double>> byWind;
  long rows = 0, above = 0;
  for (const std::vector<std::string>& cells : table.rows) {
    const double speed = std::stod(cells.at(impact));
    byWind[cells.at(windSeed)].push_back(speed);
    above += speed > 120.0;
    ++rows;
  }
  EXPECT_EQ(rows, 200);
  EXPECT_EQ(byWind.size(), 20u);
  for (const auto& [seed, speeds] : byWind) {  // each wind's ten altimeter draws land apart
    ASSERT_EQ(speeds.size(), 10u) << seed;
    EXPECT_GT(*std::max_element(speeds.begin(), speeds.end()) - *std::min_element(speeds.begin(), speeds.end()), 1.0) << seed;
  }
  const std::string json = test::slurp(dir / "out/sweep.json");
  EXPECT_NE(json.find("\"count\": " + std::to_string(above)), std::string::npos) << above;  // the exceedance its rows show
}

TEST(WindRefusals, NameTheKeyAndWhatWouldDo) {
  // A horizontal wind on a model that moves bodies vertically only.
  try {
    runEngine(Engine::Simbody, tustin("wind: {speed: 5 kn}\n", "prsls.urdf"));
    FAIL() << "ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a planar model"), std::string::npos) << e.what();
  }
  // The analytic engine's air moves steadily or not at all: a gust is the multibody engine's.
  try {
    runEngine(Engine::Analytic, tustin("wind: {vertical: 2 ft/s, gust: {amplitude: 3 ft/s, axis: vertical}}\n"));
    FAIL() << "ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.gust"), std::string::npos) << e.what();
  }
  // An updraft that holds the system up never lands it.
  try {
    runEngine(Engine::Analytic, tustin("wind: {vertical: 30 ft/s}\n"));
    FAIL() << "ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wind.vertical"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("never comes down"), std::string::npos) << e.what();
  }
  // A profile needs the ground.
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:")) + "wind: {speed: 5 kn, profile: power_law}\nsimulation: {max_time: 1 s}\n";
  EXPECT_THROW(runEngine(Engine::Simbody, loadScenarioText(text, "t.yaml", ".")), InputError);
  // A key of another profile.
  EXPECT_THROW(tustin("wind: {speed: 5 kn, exponent: 0.2}\n"), InputError);
}

/// The Tustin retractor and canopy in a steady vertical wind `w` ft/s (up positive), its
/// simulation section `simulation`; consistent, on `scheme`.
Scenario inVerticalWind(double w, const std::string& simulation, const std::string& scheme = "adaptive",
                        const std::string& landing = "") {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  std::ostringstream wind;
  wind.precision(17);
  if (w != 0) wind << "wind: {vertical: " << w << " ft/s}\n";
  return loadScenarioText(text + wind.str() + landing + "simulation:\n  scheme: " + scheme + "\n" + simulation, "t.yaml", ".");
}

TEST(VerticalWind, TheAnalyticRunInASteadyUpdraftIsTheStillAirRunCarriedUp) {
  // Drag acts on the airspeed, so the motion through the air is the still air's: over the ground
  // every velocity gains w (up), every height w·t, and the piston, tension and drag are unchanged.
  // The station schemes put their stations at the same piston travel, so the same instants;
  // the adaptive scheme's steps see other velocities in its error norm.
  for (const std::string scheme : {"refined", "adaptive"}) {
    SCOPED_TRACE(scheme);
    for (const double feetPerSecond : {4.0, -6.0}) {
      const RunResult still = runEngine(Engine::Analytic, inVerticalWind(0, "  max_time: 1.2 s\n", scheme));
      const RunResult moving = runEngine(Engine::Analytic, inVerticalWind(feetPerSecond, "  max_time: 1.2 s\n", scheme));
      const double w = feetPerSecond * kFoot;
      ASSERT_FALSE(moving.history.empty());
      // The station schemes' rows pair one to one (the same instants to round-off); the adaptive
      // scheme's share the first and the last (max_time).
      std::vector<std::pair<std::size_t, std::size_t>> pairs{{0, 0}, {still.history.size() - 1, moving.history.size() - 1}};
      if (scheme == "refined") {
        ASSERT_EQ(still.history.size(), moving.history.size());
        for (std::size_t i = 1; i + 1 < still.history.size(); ++i) pairs.emplace_back(i, i);
      }
      double worst = 0;
      for (const auto& [i, j] : pairs) {
        const Station &p = still.history[i], &q = moving.history[j];
        ASSERT_NEAR(p.time, q.time, 1e-12);
        const ThreeMassMotion &a = p.motion, &b = q.motion;
        worst = std::max({worst, std::abs(b.payloadVelocity - (a.payloadVelocity + w)),
                          std::abs(b.confluenceVelocity - (a.confluenceVelocity - w)),
                          std::abs(b.payloadDisplacement - (a.payloadDisplacement + w * p.time)),
                          std::abs(b.pistonDisplacement - a.pistonDisplacement),
                          std::abs(q.lineTension - p.lineTension) / 500, std::abs(q.parachuteForce - p.parachuteForce) / 500});
      }
      EXPECT_LT(worst, scheme == "refined" ? 1e-9 : 1e-7) << feetPerSecond << " ft/s";
      // The wind's work is its own channel; the ledger closes.
      ASSERT_EQ(moving.extensionChannels, std::vector<std::string>{"wind"});
      EXPECT_LT(summarize(moving).energyResidualShare, scheme == "refined" ? 1e-4 : 1e-8);
      EXPECT_TRUE(still.extensionChannels.empty());  // still air keeps the report's columns
    }
  }
}

TEST(VerticalWind, BothEnginesAgreeInUpdraftsAndDowndraftsToTheGround) {
  // A seeded spread of winds and heights: touchdown while retracting and after the lock.
  std::mt19937_64 draws(25);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int draw = 0; draw < 6; ++draw) {
    const double w = -8 + 16 * unit(draws), height = 6 + 20 * unit(draws);
    std::ostringstream simulation;
    simulation << "  max_time: 4 s\n  activation_height: " << height << " ft\n";
    SCOPED_TRACE(std::to_string(w) + " ft/s, " + simulation.str());
    const Scenario s = inVerticalWind(w, simulation.str());
    const RunResult analytic = runEngine(Engine::Analytic, s), multibody = runEngine(Engine::Simbody, s, tightSettings());
    ASSERT_TRUE(analytic.impact && multibody.impact);
    EXPECT_NEAR(analytic.impact->speed / multibody.impact->speed, 1.0, 1e-7);
    EXPECT_NEAR(analytic.impact->time, multibody.impact->time, 1e-8);
    // The wind's work, on both engines its own channel, agrees; each ledger closes.
    const std::vector<std::string> names = historyColumns(analytic);
    const auto column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "wind_work_inlbf") - names.begin());
    ASSERT_LT(column, names.size());
    const double a = historyValue(analytic, analytic.history.back(), column);
    const std::vector<std::string> other = historyColumns(multibody);
    const auto otherColumn = static_cast<std::size_t>(std::find(other.begin(), other.end(), "wind_work_inlbf") - other.begin());
    ASSERT_LT(otherColumn, other.size());
    EXPECT_NEAR(a, historyValue(multibody, multibody.history.back(), otherColumn), 1e-6 * std::abs(a) + 1e-9);
    EXPECT_LT(summarize(analytic).energyResidualShare, 1e-8);
  }
}

TEST(VerticalWind, AHoneycombLandingInADowndraftAgreesOnBothEngines) {
  const Scenario s = inVerticalWind(-3, "  max_time: 4 s\n  activation_height: 10 ft\n", "adaptive",
                                    "landing:\n  pad: honeycomb\n  crush_stress: 8 psi\n  pad_area: 1 ft^2\n"
                                    "  pad_thickness: 6 in\n  follow_for: 0.4 s\n");
  const RunResult analytic = runEngine(Engine::Analytic, s), multibody = runEngine(Engine::Simbody, s, tightSettings());
  ASSERT_TRUE(analytic.landing && multibody.landing);
  EXPECT_NEAR(analytic.landing->contactSpeed / multibody.landing->contactSpeed, 1.0, 1e-6);
  EXPECT_NEAR(analytic.landing->strokeUsed, multibody.landing->strokeUsed, 1e-6 * 0.0254);
  EXPECT_NEAR(analytic.landing->peakDeceleration / multibody.landing->peakDeceleration, 1.0, 1e-6);
  EXPECT_EQ(analytic.extensionChannels, (std::vector<std::string>{"wind", "pad"}));
  EXPECT_LT(summarize(analytic).energyResidualShare, 1e-7);
}

TEST(VerticalWind, TheLockedDescentInMovingAirFallsAtTheAirspeedLessTheWind) {
  // M·du/dt = W − C1·u|u| through the air, s = u − w over the ground: a rising start (s0 < 0)
  // in an updraft, a fast start in a downdraft. drop(timeToDrop(x)) = x; the speed is the
  // drop's slope; speedAtDrop agrees with speed at the time.
  const double mass = 3, weight = 280, drag = 4.2;  // SI; VT = √(W/C1) ≈ 8.2 m/s
  for (const auto& [start, wind] : std::vector<std::pair<double, double>>{{-1.5, 1.2}, {14.0, -2.0}, {2.0, 1.5}}) {
    const LockedDescent descent(mass, weight, drag, start, wind);
    const LockedDescent air(mass, weight, drag, start + wind);
    for (const double t : {0.0, 0.05, 0.3, 1.0, 3.0}) {
      EXPECT_NEAR(descent.speed(t), air.speed(t) - wind, 1e-12);
      EXPECT_NEAR(descent.drop(t), air.drop(t) - wind * t, 1e-12);
      const double h = 1e-5;
      EXPECT_NEAR((descent.drop(t + h) - descent.drop(t > h ? t - h : t)) / (t > h ? 2 * h : h), descent.speed(t),
                  t > h ? 1e-7 : 1e-3);
    }
    for (const double x : {0.5, 2.0, 10.0}) {
      const double t = descent.timeToDrop(x);
      EXPECT_NEAR(descent.drop(t), x, 1e-12 * (1 + x));
      EXPECT_NEAR(descent.speedAtDrop(x), descent.speed(t), 1e-10);
      EXPECT_GT(descent.speed(t), 0);
    }
    if (start < 0) {  // a distance above the highest point: its time and no speed
      const double apex = descent.timeToDrop(-1e3);
      EXPECT_NEAR(descent.speed(apex), 0, 1e-12);
      EXPECT_EQ(descent.speedAtDrop(-1e3), 0.0);
    }
  }
}

TEST(VerticalWind, ASteadyVerticalWindAloneRunsOnTheAnalyticEngineByDefault) {
  EXPECT_EQ(automaticEngine(inVerticalWind(4, "  max_time: 1 s\n")), Engine::Analytic);
  EXPECT_EQ(automaticEngine(tustin("wind: {vertical: 2 ft/s, gust: {amplitude: 3 ft/s, axis: vertical}}\n")),
            Engine::Simbody);
}

}  // namespace
}  // namespace prsls
