#include "prsls/output/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace prsls {

std::string formatRoundTrip(double value, const char* what) {
  if (!std::isfinite(value)) throw NonFiniteOutput(std::string("non-finite value for ") + what);
  if (value == 0.0) value = 0.0;  // no "-0"
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string formatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace prsls
