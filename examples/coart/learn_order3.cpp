// Instantiations for models of max order 3 (see by_order.hpp).
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order3(const LearnJob& job) { return learn_order<3>(job); }
nlohmann::json info_order3(const ModelJob& job) { return info_order<3>(job); }
nlohmann::json eval_order3(const EvalJob& job) { return eval_order<3>(job); }
SynthResult synth_order3(const SynthJob& job) { return synth_order<3>(job); }
}  // namespace coart::tool
