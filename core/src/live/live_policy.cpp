#include "implab/live_policy.h"

#include <sstream>

namespace implab {

const char* livePolicyName(LivePolicy p) {
  switch (p) {
    case LivePolicy::kInstant: return "instant";
    case LivePolicy::kSlew: return "slew";
    case LivePolicy::kFilter: return "filter";
  }
  return "instant";
}

bool parseLivePolicy(const std::string& name, LivePolicy* out) {
  for (LivePolicy p : {LivePolicy::kInstant, LivePolicy::kSlew, LivePolicy::kFilter}) {
    if (name == livePolicyName(p)) {
      *out = p;
      return true;
    }
  }
  return false;
}

std::string describeLiveParams(const LiveParams& p) {
  std::ostringstream os;
  os.precision(6);
  switch (p.policy) {
    case LivePolicy::kInstant: os << "instant"; break;
    case LivePolicy::kSlew: os << "slew " << p.rate << " /s"; break;
    case LivePolicy::kFilter: os << "filter τ = " << p.tau << " s"; break;
  }
  return os.str();
}

}  // namespace implab
