// Instantiations for the models of max order 2, degrees 1..4 (ToolPart<0>, see by_order.hpp):
// eval and synth; eval_order2_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order2(const EvalJob& job) { return eval_part<ToolPart<0>>(job); }
SynthResult synth_order2(const SynthJob& job) { return synth_part<ToolPart<0>>(job); }
}  // namespace coart::tool
