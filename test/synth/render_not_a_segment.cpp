// Compile-fail test: rendering a plan whose segments are not coart::Segment must stop with
// coart's message. Built by ctest with -fsyntax-only; it passes when the output contains
// IS_NOT_A_SEGMENT.
#include <coart/synth/render.hpp>

struct NoWeights {  // a span, but no weight(m, t)
  int first = 0;
  int order = 2;
};

int main() {
  coart::Plan<coart::TriphoneModel, NoWeights> plan;
  coart::Renderer<decltype(plan)> r;
  (void)r;
}
