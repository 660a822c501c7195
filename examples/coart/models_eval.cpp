// eval for every model type (models.hpp).
#include "models.hpp"

namespace coart::tool {
nlohmann::json run_eval(const EvalJob& job) { return eval_part<AllModelTypes>(job); }
}  // namespace coart::tool
