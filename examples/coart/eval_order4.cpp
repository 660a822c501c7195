// Instantiations for models of max order 4 (see by_order.hpp): eval and synth.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json eval_order4(const EvalJob& job) { return eval_order<4>(job); }
SynthResult synth_order4(const SynthJob& job) { return synth_order<4>(job); }
}  // namespace coart::tool
