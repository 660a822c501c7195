// The bodies of coart/synth/synthesize.hpp (core/precompiled.hpp): synthesize() keeps its body in
// the header (it takes key shapes and planners of the user's types); here are the instances the
// library compiles, for the channel-vector key set and every model type of COART_MODEL_GRID.
#include <coart/synth/synthesize.hpp>

#ifdef COART_PRECOMPILED
#include <coart/model/model.hpp>

namespace coart {
#define COART_DETAIL_INSTANCES(D, N)                                                \
  template Animation detail::synthesize_model(const Model<Degree<D>, MaxOrder<N>>&, \
                                              const PhoneSequence&, const KeySet&,  \
                                              const SynthOptions&, std::span<const KeyOverride>);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
}  // namespace coart
#endif
