// Instantiations for models of max order 2 (see by_order.hpp): learn and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order2(const LearnJob& job) { return learn_order<2>(job); }
nlohmann::json info_order2(const ModelJob& job) { return info_order<2>(job); }
}  // namespace coart::tool
