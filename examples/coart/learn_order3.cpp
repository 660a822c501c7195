// Instantiations for the models of max order 3, degrees 1..4 (ToolPart<2>, see by_order.hpp):
// learn, sweep and info; learn_order3_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order3(const LearnJob& job) { return learn_part<ToolPart<2>>(job); }
SweepRow sweep_order3(const LearnJob& job) { return sweep_part<ToolPart<2>>(job); }
nlohmann::json info_order3(const ModelJob& job) { return info_part<ToolPart<2>>(job); }
}  // namespace coart::tool
