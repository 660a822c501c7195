// Compile-fail test: rendering into a type that is not a key shape must stop with one coart
// message at the call. Built by ctest with -fsyntax-only; it passes when the output contains
// IS_NOT_A_KEY_SHAPE.
#include <coart/synth/render.hpp>

struct Unadapted {  // no KeyShapeTraits, not a Hana struct
  float jawOpen, mouthClose;
};

int main() {
  coart::KeySet set;
  set.phone_keys = Eigen::MatrixXd::Zero(1, 2);
  set.origin = Eigen::VectorXd::Zero(2);
  coart::SampleKeys<Eigen::VectorXd> keys(set);
  coart::Plan<coart::TriphoneModel> plan;
  coart::Renderer<decltype(plan)> r;
  Unadapted out{};
  r.frame(plan, keys, 0.5, out);
}
