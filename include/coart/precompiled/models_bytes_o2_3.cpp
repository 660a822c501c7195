// coart::precompiled: the model file (model_to_bytes, model_from_bytes) for the model types of
// max order 2 and 3 (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_BYTES(n) COART_DETAIL_BYTES_O##n
#define COART_DETAIL_BYTES_O2
#define COART_DETAIL_BYTES_O3
#define COART_DETAIL_BYTES_O4 extern  // models_bytes_o4.cpp

#include <coart/model/model_file.hpp>
