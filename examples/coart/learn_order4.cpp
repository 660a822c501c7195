// Instantiations for models of max order 4 (see by_order.hpp): learn and info.
#include "by_order.hpp"

namespace coart::tool {
nlohmann::json learn_order4(const LearnJob& job) { return learn_order<4>(job); }
nlohmann::json info_order4(const ModelJob& job) { return info_order<4>(job); }
}  // namespace coart::tool
