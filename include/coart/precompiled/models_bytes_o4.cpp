// coart::precompiled: the model file (model_to_bytes, model_from_bytes) for the model types of
// max order 4 (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_BYTES_O4

#include <coart/io/model_file.hpp>
