// Instantiations for the models of max order 2, degrees 5..8 (ToolPart<1>, see by_order.hpp):
// learn, sweep and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order2_high(const LearnJob& job) { return learn_part<ToolPart<1>>(job); }
SweepRow sweep_order2_high(const LearnJob& job) { return sweep_part<ToolPart<1>>(job); }
nlohmann::json info_order2_high(const ModelJob& job) { return info_part<ToolPart<1>>(job); }
}  // namespace coart::tool
