// Instantiations for the models of max order 3, degrees 5..8 (ToolPart<3>, see by_order.hpp):
// eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order3_high(const EvalJob& job) { return eval_part<ToolPart<3>>(job); }
SynthResult synth_order3_high(const SynthJob& job) { return synth_part<ToolPart<3>>(job); }
}  // namespace coart::tool
