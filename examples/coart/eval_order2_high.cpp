// Instantiations for the models of max order 2, degrees 5..8 (ToolPart<1>, see by_order.hpp):
// eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order2_high(const EvalJob& job) { return eval_part<ToolPart<1>>(job); }
SynthResult synth_order2_high(const SynthJob& job) { return synth_part<ToolPart<1>>(job); }
}  // namespace coart::tool
