// Instantiations for models of max order 3 (see by_order.hpp): learn and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order3(const LearnJob& job) { return learn_order<3>(job); }
nlohmann::json info_order3(const ModelJob& job) { return info_order<3>(job); }
}  // namespace coart::tool
