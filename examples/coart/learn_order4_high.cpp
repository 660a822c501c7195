// Instantiations for the models of max order 4, degrees 5..8 (ToolPart<5>, see by_order.hpp):
// learn, sweep and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order4_high(const LearnJob& job) { return learn_part<ToolPart<5>>(job); }
SweepRow sweep_order4_high(const LearnJob& job) { return sweep_part<ToolPart<5>>(job); }
nlohmann::json info_order4_high(const ModelJob& job) { return info_part<ToolPart<5>>(job); }
}  // namespace coart::tool
