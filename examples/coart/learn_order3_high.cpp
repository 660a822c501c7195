// Instantiations for the models of max order 3, degrees 5..8 (ToolPart<3>, see by_order.hpp):
// learn, sweep and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order3_high(const LearnJob& job) { return learn_part<ToolPart<3>>(job); }
SweepRow sweep_order3_high(const LearnJob& job) { return sweep_part<ToolPart<3>>(job); }
nlohmann::json info_order3_high(const ModelJob& job) { return info_part<ToolPart<3>>(job); }
}  // namespace coart::tool
