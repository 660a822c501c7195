// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis
// (model_types.inc) for the model types of max order 3 and degrees 5 and 6 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O3_D5_6

#include "model_types.inc"
