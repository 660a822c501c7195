// The bodies of coart/learn/relations.hpp (core/precompiled.hpp).
#include <coart/learn/relations.hpp>

namespace coart {

COART_FUNCTION_BODY
std::vector<PhoneSample> phone_samples(const std::vector<double>& times,
                                       const PhoneSequence& phones) {
  std::vector<PhoneSample> s;
  if (times.empty()) return s;
  std::size_t f = 0;
  for (std::size_t p = 0; p < phones.phones.size(); ++p) {
    const double mid = phones.phones[p].mid();
    if (mid < times.front() || mid > times.back()) continue;
    while (f + 1 < times.size() && times[f + 1] <= mid) ++f;
    std::size_t best = f;
    if (f + 1 < times.size() && times[f + 1] - mid < mid - times[f]) best = f + 1;
    s.push_back({phones.phones[p].id, static_cast<Eigen::Index>(best), times[best], p});
  }
  return s;
}
}  // namespace coart
