// Key shapes of any kind: an ARKit-style struct adapted with Boost.Hana, an Eigen vector of PCA
// coefficients and a #V by 3 mesh all blend through the same call.
#include <coart/core/concepts.hpp>

#include <boost/hana/define_struct.hpp>

#include <array>
#include <cstdio>

// [struct]
struct Mouth {
  BOOST_HANA_DEFINE_STRUCT(Mouth, (float, jawOpen), (float, mouthClose), (float, mouthPucker),
                           (float, mouthSmileLeft), (float, mouthSmileRight));
};
static_assert(coart::KeyShape<Mouth>);
// [struct]

int main() {
  // [blend]
  const Mouth aa{0.7f, 0.0f, 0.0f, 0.1f, 0.1f};  // open vowel
  const Mouth uw{0.2f, 0.0f, 0.8f, 0.0f, 0.0f};  // rounded vowel
  Mouth frame{};
  coart::blend(std::array{0.4, 0.6}, std::array{&aa, &uw}, frame);
  const auto names = coart::channel_names<Mouth>();
  for (std::size_t i = 0; i < names.size(); ++i)
    std::printf("%.*s=%.2f ", static_cast<int>(names[i].size()), names[i].data(),
                coart::KeyShapeTraits<Mouth>::coeffs(frame)[static_cast<Eigen::Index>(i)]);
  std::printf("\n");
  // [blend]

  Eigen::Matrix<float, Eigen::Dynamic, 3> neutral =
      Eigen::Matrix<float, Eigen::Dynamic, 3>::Zero(4, 3);
  Eigen::Matrix<float, Eigen::Dynamic, 3> open =
      Eigen::Matrix<float, Eigen::Dynamic, 3>::Ones(4, 3);
  auto mesh = coart::KeyShapeTraits<decltype(neutral)>::zero_like(neutral);
  coart::blend(std::array{0.5f, 0.5f}, std::array{&neutral, &open}, mesh);

  const bool ok = std::abs(frame.jawOpen - 0.4f) < 1e-6f &&
                  std::abs(frame.mouthPucker - 0.48f) < 1e-6f && mesh.isConstant(0.5f);
  return ok ? 0 : 1;
}
