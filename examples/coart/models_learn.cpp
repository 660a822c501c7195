// learn, sweep and info for every model type (models.hpp).
#include "models.hpp"

namespace coart::tool {
nlohmann::json learn_any(const LearnJob& job) { return learn_part<AllModelTypes>(job); }
SweepRow sweep_any(const LearnJob& job) { return sweep_part<AllModelTypes>(job); }
nlohmann::json info_any(const ModelJob& job) { return info_part<AllModelTypes>(job); }
}  // namespace coart::tool
