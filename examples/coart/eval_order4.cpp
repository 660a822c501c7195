// Instantiations for the models of max order 4, degrees 1..4 (ToolPart<4>, see by_order.hpp):
// eval and synth; eval_order4_high.cpp has 5..8.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order4(const EvalJob& job) { return eval_part<ToolPart<4>>(job); }
SynthResult synth_order4(const SynthJob& job) { return synth_part<ToolPart<4>>(job); }
}  // namespace coart::tool
