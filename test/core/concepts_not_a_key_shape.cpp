// Compile-fail test: blending a type that is not a key shape must stop with coart's message.
// Built by ctest with -fsyntax-only; the test passes when the output contains NOT_A_KEY_SHAPE.
#include <coart/core/concepts.hpp>

#include <vector>

struct Unadapted {
  float jawOpen, mouthClose;
};

int main() {
  Unadapted a{}, out{};
  coart::blend(std::vector<float>{1.0f}, std::vector<Unadapted*>{&a}, out);
}
