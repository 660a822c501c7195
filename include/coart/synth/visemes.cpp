// The bodies of coart/synth/visemes.hpp (core/precompiled.hpp).
#include <coart/synth/visemes.hpp>

#include <coart/core/nnls.hpp>

namespace coart {

COART_FUNCTION_BODY
std::vector<VisemeId> oculus_viseme_classes(std::span<const std::string> phones) {
  const auto& ps = PhoneSet::arpabet();
  const auto& vm = VisemeMap::oculus15();
  std::vector<VisemeId> out;
  for (const auto& p : phones) {
    const auto id = ps.find(p, LabelDialect::arpabet);
    if (!id) throw OptionError("visemes: '" + p + "' is not an ARPAbet phone");
    out.push_back(vm.of(*id));
  }
  return out;
}

COART_FUNCTION_BODY
VisemeKeys oculus_viseme_keys(const ModelInfo& info) {
  if (!info.key_shapes) throw OptionError("visemes: the model has no key shapes (phone means)");
  const auto& oculus = VisemeMap::oculus15().class_names();
  bool same = info.classes.size() == oculus.size();
  for (std::size_t v = 0; same && v < oculus.size(); ++v) same = info.classes[v] == oculus[v];
  if (!same) throw OptionError("visemes: the model's viseme classes are not the Oculus 15");
  const Eigen::MatrixXd phone_keys = data_key_shapes(info);
  const auto& counts = info.key_shapes->counts;
  VisemeKeys k;
  k.names.assign(oculus_viseme_targets.begin(), oculus_viseme_targets.end());
  k.channels = info.key_shapes->channels;
  k.keys = Eigen::MatrixXd::Zero(15, phone_keys.cols());
  for (Eigen::Index v = 0; v < 15; ++v) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(phone_keys.cols()), plain = sum;
    double n = 0, m = 0;
    for (Eigen::Index p = 0; p < phone_keys.rows(); ++p) {
      if (info.class_of.at(static_cast<std::size_t>(p)) != v) continue;
      const double c = counts.at(static_cast<std::size_t>(p));
      sum += c * phone_keys.row(p);
      plain += phone_keys.row(p);
      n += c;
      m += 1;
    }
    k.keys.row(v) = n > 0   ? Eigen::RowVectorXd(sum / n)
                    : m > 0 ? Eigen::RowVectorXd(plain / m)
                            : sum;
  }
  return k;
}

COART_FUNCTION_BODY
VisemeFit fit_visemes(const VisemeKeys& k, const std::vector<std::string>& channels,
                      const Eigen::MatrixXd& values) {
  constexpr int V = 14;  // the speech visemes; sil takes the rest
  if (k.keys.rows() != V + 1 || k.keys.cols() != static_cast<Eigen::Index>(k.channels.size()))
    throw DimensionError("visemes: the key shapes are not 15 by #channels");
  if (values.cols() != static_cast<Eigen::Index>(channels.size()))
    throw DimensionError("visemes: the values are not #frames by #channels");
  std::vector<Eigen::Index> col(k.channels.size());
  for (std::size_t c = 0; c < k.channels.size(); ++c) {
    Eigen::Index found = -1;
    for (std::size_t d = 0; d < channels.size() && found < 0; ++d)
      if (channels[d] == k.channels[c]) found = static_cast<Eigen::Index>(d);
    if (found < 0)
      throw OptionError("visemes: the curves have no channel '" + k.channels[c] +
                        "' of the model's key shapes");
    col[c] = found;
  }
  const auto nc = static_cast<Eigen::Index>(col.size());
  const Eigen::Matrix<double, Eigen::Dynamic, V> a = k.keys.bottomRows(V).transpose();  // #C by 14
  const Eigen::Matrix<double, V, V> g = a.transpose() * a;
  VisemeFit fit;
  fit.names = k.names;
  fit.weights = Eigen::MatrixXd::Zero(values.rows(), V + 1);
  double err = 0, mag = 0;
  Eigen::VectorXd y(nc);
  for (Eigen::Index f = 0; f < values.rows(); ++f) {
    for (Eigen::Index c = 0; c < nc; ++c) y[c] = values(f, col[static_cast<std::size_t>(c)]);
    if (!y.allFinite())
      throw NumericError("visemes: frame " + std::to_string(f) + " is not finite");
    const Eigen::Matrix<double, V, 1> rhs = a.transpose() * y;
    const auto r = nnls_gram<V, double>(g, rhs, y.squaredNorm());
    fit.weights.block(f, 1, 1, V) = r.x.transpose();
    fit.weights(f, 0) = std::max(0.0, 1.0 - r.x.sum());
    err += (a * r.x - y).squaredNorm();
    mag += y.squaredNorm();
  }
  const double n = static_cast<double>(values.rows() * nc);
  fit.rmse = n > 0 ? std::sqrt(err / n) : 0;
  fit.rms = n > 0 ? std::sqrt(mag / n) : 0;
  return fit;
}
}  // namespace coart
