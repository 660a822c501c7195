// Instantiations for the models of max order 3, degrees 1..4 (ToolPart<2>, see by_order.hpp):
// eval and synth; eval_order3_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order3(const EvalJob& job) { return eval_part<ToolPart<2>>(job); }
SynthResult synth_order3(const SynthJob& job) { return synth_part<ToolPart<2>>(job); }
}  // namespace coart::tool
