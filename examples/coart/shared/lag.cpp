// The lag of coart learn, sweep and cv: given, or searched by resynthesis on the dataset (its own
// translation unit: the search learns and renders a model).
#include "tool.hpp"

#define COART_DETAIL_INSIDE
#include <coart/core/text.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/learn/lag.hpp>

#include <cmath>

namespace coart::tool {

double given_lag(const InputOptions& o) {
  if (o.lag == "auto") return NAN;
  double lag;
  if (!try_parse_double(o.lag, lag) || !(std::abs(lag) <= 5))
    throw OptionError("--lag '" + o.lag + "': expected seconds (|lag| <= 5) or 'auto'");
  return lag;
}

double resolve_lag(const InputOptions& o, const Dataset& ds, nlohmann::json* report) {
  if (o.lag != "auto") {
    const double lag = given_lag(o);
    if (report) (*report)["lag"] = {{"value", lag}, {"source", "given"}};
    return lag;
  }
  LagOptions lo;
  lo.learn = learn_options(o.recipe);
  progress("searching the lag in -0.3..0.3 s");
  const LagSearch s = estimate_lag(ds, lo);  // LagSearchModel: cubic diphones
  progress_done();
  if (report)
    (*report)["lag"] = {{"value", s.best},
                        {"source", "auto"},
                        {"criterion", "resynthesis"},
                        {"lags", s.lags},
                        {"scores", s.scores}};
  return s.best;
}

}  // namespace coart::tool
