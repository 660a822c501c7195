// Instantiations for the models of max order 4, degrees 5..8 (ToolPart<5>, see by_order.hpp):
// eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order4_high(const EvalJob& job) { return eval_part<ToolPart<5>>(job); }
SynthResult synth_order4_high(const SynthJob& job) { return synth_part<ToolPart<5>>(job); }
}  // namespace coart::tool
