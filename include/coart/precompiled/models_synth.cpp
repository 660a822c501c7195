// coart::precompiled: synthesize<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_SYNTH(n)  // every order

#include <coart/synth/synthesize.hpp>
