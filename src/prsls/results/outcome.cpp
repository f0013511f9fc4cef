#include "prsls/results/outcome.hpp"

namespace prsls {

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Soft: return "soft";
    case Outcome::Hard: return "hard";
    case Outcome::Hover: return "hover";
    case Outcome::Stalled: return "stalled";
    case Outcome::ThrownUp: return "thrown_up";
    case Outcome::NotLanded: return "not_landed";
    case Outcome::Invalid: return "invalid";
  }
  return "?";
}

Outcome landingOutcome(bool stalled, bool thrownUp, std::optional<double> impactSpeed, double slowTimeInLastFoot,
                       double targetSpeed) {
  if (stalled) return Outcome::Stalled;
  if (thrownUp) return Outcome::ThrownUp;
  if (!impactSpeed) return Outcome::NotLanded;
  if (isHover(*impactSpeed, slowTimeInLastFoot)) return Outcome::Hover;
  return *impactSpeed <= targetSpeed ? Outcome::Soft : Outcome::Hard;
}

}  // namespace prsls
