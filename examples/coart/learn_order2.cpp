// Instantiations for the models of max order 2, degrees 1..4 (ToolPart<0>, see by_order.hpp):
// learn, sweep and info; learn_order2_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order2(const LearnJob& job) { return learn_part<ToolPart<0>>(job); }
SweepRow sweep_order2(const LearnJob& job) { return sweep_part<ToolPart<0>>(job); }
nlohmann::json info_order2(const ModelJob& job) { return info_part<ToolPart<0>>(job); }
}  // namespace coart::tool
