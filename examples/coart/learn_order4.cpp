// Instantiations for the models of max order 4, degrees 1..4 (ToolPart<4>, see by_order.hpp):
// learn, sweep and info; learn_order4_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order4(const LearnJob& job) { return learn_part<ToolPart<4>>(job); }
SweepRow sweep_order4(const LearnJob& job) { return sweep_part<ToolPart<4>>(job); }
nlohmann::json info_order4(const ModelJob& job) { return info_part<ToolPart<4>>(job); }
}  // namespace coart::tool
