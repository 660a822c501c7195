// Instantiations for models of max order 2 (see by_order.hpp): eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order2(const EvalJob& job) { return eval_order<2>(job); }
SynthResult synth_order2(const SynthJob& job) { return synth_order<2>(job); }
}  // namespace coart::tool
