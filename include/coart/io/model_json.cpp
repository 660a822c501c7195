// The bodies of coart/io/model_json.hpp (core/precompiled.hpp).
#include <coart/io/model_json.hpp>

namespace coart {

COART_FUNCTION_BODY
nlohmann::json blend_to_json(const ModelInfo::Blend& b) {
  return {{"name", b.name()},
          {"linear", b.linear},
          {"alpha", b.dominance.alpha},
          {"theta", b.dominance.theta},
          {"c", b.dominance.c},
          {"timing", b.dominance.timing},
          {"undershoot", b.dominance.undershoot},
          {"solved_keys", b.keys.size() > 0},
          {"gain", std::vector<double>(b.gain.data(), b.gain.data() + b.gain.size())},
          {"articulation", b.articulation}};
}

template <class M>
nlohmann::json model_to_json(const M& m) {
  constexpr int D = M::degree;
  const auto& info = m.info;
  nlohmann::json j = {{"format", "coart model"},
                      {"version", model_file_version},
                      {"degree", D},
                      {"max_order", M::max_order},
                      {"shrink", info.shrink},
                      {"lag", info.lag},
                      {"pca_dims", info.pca_dims},
                      {"pca_covered", info.pca_covered},
                      {"training_frames", info.training_frames},
                      {"training_phones", info.training_phones},
                      {"phones", info.phones},
                      {"classes", info.classes}};
  auto entry = [&](const auto& e) {
    nlohmann::json curves = nlohmann::json::array();
    for (const auto& c : e.curves) {
      std::vector<double> v(c.coeffs().data(), c.coeffs().data() + D + 1);
      curves.push_back(v);
    }
    return nlohmann::json{
        {"error", e.error}, {"count", e.count}, {"points", e.points}, {"curves", curves}};
  };
  nlohmann::json orders = nlohmann::json::array();
  M::for_each_order([&](auto order) {
    constexpr int N = decltype(order)::value;
    nlohmann::json exact = nlohmann::json::array(), cls = nlohmann::json::array();
    for (const auto& [k, e] : m.template table<N>()) {
      auto je = entry(e);
      std::vector<std::string> key;
      for (auto p : k) key.push_back(p < info.phones.size() ? info.phones[p] : std::to_string(p));
      je["phones"] = key;
      exact.push_back(je);
    }
    for (const auto& [k, e] : m.template class_table<N>()) {
      auto je = entry(e);
      std::vector<std::string> key;
      for (auto c : k) key.push_back(c < info.classes.size() ? info.classes[c] : std::to_string(c));
      je["classes"] = key;
      cls.push_back(je);
    }
    orders.push_back({{"order", N},
                      {"pooled", entry(m.template pooled<N>())},
                      {"ngrams", exact},
                      {"class_ngrams", cls}});
  });
  j["orders"] = orders;
  if (info.key_shapes) {
    j["key_shapes"] = {
        {"channels", info.key_shapes->channels},
        {"pca_dims", info.key_shapes->pca_basis.cols()},
        {"solved", info.key_shapes->solved.size() > 0},
        {"normalized", info.key_shapes->frame.empty()
                           ? "none"
                           : std::string(centre_name(info.key_shapes->frame.centre))}};
  }
  nlohmann::json blends = nlohmann::json::array();
  for (const auto& b : info.blends) blends.push_back(blend_to_json(b));
  j["blends"] = blends;
  return j;
}

#ifdef COART_PRECOMPILED
#define COART_DETAIL_INSTANCES(D, N) \
  template nlohmann::json model_to_json(const Model<Degree<D>, MaxOrder<N>>&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
