#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate {

const char* to_string(State s) {
  switch (s) {
    case State::Initialising: return "initialising";
    case State::Tracking: return "tracking";
    case State::Lost: return "lost";
  }
  return "?";
}

const char* to_string(Method m) { return m == Method::Paper ? "paper" : "own"; }

}  // namespace flydar::rate
