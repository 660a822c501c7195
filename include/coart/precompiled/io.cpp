// coart::precompiled: the instantiations of the model file's untyped parts
// (model/model_file.hpp; core/precompiled.hpp).
#define COART_PRECOMPILED_IO

#include <coart/model/model_file.hpp>
