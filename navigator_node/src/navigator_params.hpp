// Every parameter of the navigator, with its default, in one struct.
#pragma once

#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/param_binder.hpp"
#include "navigation.hpp"

namespace dtrrt::navigator {

struct NavigatorParams {
  NavigationParams navigation;
  double rate_hz = 20.0;           // the loop: requests answered, targets sent, goals judged
  double feedback_hz = 10.0;       // feedback while a goal runs
  double result_timeout_s = 10.0;  // results are kept this long after a goal ends (Jazzy's 10 s)
  std::string frame_id = "map";    // goals in another frame are aborted
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, NavigatorParams& p);
Expected<void> validate(const NavigatorParams& p);

}  // namespace dtrrt::navigator
