// coart::precompiled: synthesize<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_SYNTH_O2
#define COART_PRECOMPILED_MODELS_SYNTH_O3
#define COART_PRECOMPILED_MODELS_SYNTH_O4

#include <coart/synth/synthesize.hpp>
