// Checks a creeping strap's history.csv (written by `prsls --plugin libcreeping_strap.so run …`)
// against its own physics, from the columns the element declared:
//   the rest length only grows (dL0/dt = T/c ≥ 0) and grows by ∫T/c dt;
//   the tension is k·s while taut;
//   the spring's work is minus the change of ½k·s² (closed form), the creep's is −∫T²/c dt < 0;
//   the energy ledger closes with both channels in it.
// Usage: check_strap_history HISTORY.csv STIFFNESS_N_PER_M CREEP_DAMPING_N_S_PER_M; exit 0 when all hold.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr double kMetre = 0.0254;            // per inch
constexpr double kNewton = 4.4482216152605;  // per lbf

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

bool report(const char* what, bool holds, double got, double expected) {
  std::printf("  %-44s %s (%.6g vs %.6g)\n", what, holds ? "yes" : "NO", got, expected);
  return holds;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s HISTORY.csv STIFFNESS_N_PER_M CREEP_DAMPING_N_S_PER_M\n", argv[0]);
    return 2;
  }
  std::ifstream file(argv[1]);
  std::string line;
  if (!std::getline(file, line)) {
    std::fprintf(stderr, "%s: empty or missing\n", argv[1]);
    return 2;
  }
  const std::vector<std::string> header = cells(line);
  std::map<std::string, std::vector<double>> column;
  while (std::getline(file, line)) {
    const std::vector<std::string> row = cells(line);
    for (std::size_t i = 0; i < header.size() && i < row.size(); ++i) column[header[i]].push_back(std::atof(row[i].c_str()));
  }
  for (const char* needed : {"time_s", "strap_rest_length_in", "strap_stretch_in", "strap_tension_lbf",
                             "strap_elastic_work_inlbf", "strap_creep_work_inlbf", "energy_residual_inlbf", "gas_work_inlbf"})
    if (!column.count(needed)) {
      std::fprintf(stderr, "%s: no column %s\n", argv[1], needed);
      return 1;
    }
  const double k = std::atof(argv[2]), c = std::atof(argv[3]);
  const auto& t = column["time_s"];
  const std::size_t n = t.size();
  std::vector<double> restLength(n), stretch(n), tension(n);
  for (std::size_t i = 0; i < n; ++i) {
    restLength[i] = column["strap_rest_length_in"][i] * kMetre;
    stretch[i] = column["strap_stretch_in"][i] * kMetre;
    tension[i] = column["strap_tension_lbf"][i] * kNewton;
  }
  double grows = 0, tensionError = 0, creepIntegral = 0, lengthening = 0, residual = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      grows = std::min(grows, restLength[i] - restLength[i - 1]);
      const double dt = t[i] - t[i - 1];
      creepIntegral += -0.5 * (tension[i] * tension[i] + tension[i - 1] * tension[i - 1]) / c * dt;
      lengthening += 0.5 * (tension[i] + tension[i - 1]) / c * dt;
    }
    tensionError = std::max(tensionError, std::abs(tension[i] - k * std::max(stretch[i], 0.0)));
    residual = std::max(residual, std::abs(column["energy_residual_inlbf"][i]));
  }
  const double toJoule = kMetre * kNewton;
  const double elasticWork = column["strap_elastic_work_inlbf"].back() * toJoule;
  const double creepWork = column["strap_creep_work_inlbf"].back() * toJoule;
  const double storedChange = 0.5 * k * (stretch.back() * stretch.back() - stretch.front() * stretch.front());
  const double gasWork = column["gas_work_inlbf"].back();
  std::printf("%s: %zu rows, rest length %.4f -> %.4f in\n", argv[1], n, restLength.front() / kMetre,
              restLength.back() / kMetre);
  bool ok = true;
  ok &= report("rest length never shortens (m)", grows >= -1e-12, grows, 0);
  ok &= report("rest length grows by the integral of T/c (m)",
               std::abs(restLength.back() - restLength.front() - lengthening) <= 1e-3 * lengthening + 1e-9,
               restLength.back() - restLength.front(), lengthening);
  ok &= report("tension is k*s while taut (N)", tensionError <= 1e-6 * (1 + *std::max_element(tension.begin(), tension.end())),
               tensionError, 0);
  ok &= report("spring work = -change of 1/2 k s^2 (J)", std::abs(elasticWork + storedChange) <= 1e-3 * std::abs(storedChange) + 1e-9,
               elasticWork, -storedChange);
  ok &= report("creep work = -integral of T^2/c, and < 0 (J)",
               creepWork < 0 && std::abs(creepWork - creepIntegral) <= 1e-3 * std::abs(creepIntegral), creepWork, creepIntegral);
  ok &= report("energy ledger closes (in-lbf, vs 1e-6 gas work)", residual <= 1e-6 * gasWork, residual, 1e-6 * gasWork);
  return ok ? 0 : 1;
}
