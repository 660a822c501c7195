// Instantiations for models of max order 3 (see by_order.hpp): eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order3(const EvalJob& job) { return eval_order<3>(job); }
SynthResult synth_order3(const SynthJob& job) { return synth_order<3>(job); }
}  // namespace coart::tool
