// synth for every model type (models.hpp).
#include "models.hpp"

namespace coart::tool {
SynthResult run_synth(const SynthJob& job) { return synth_part<AllModelTypes>(job); }
}  // namespace coart::tool
