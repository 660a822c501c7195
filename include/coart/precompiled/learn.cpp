// coart::precompiled: the instantiations of learning apart from the model types: the dataset,
// key shapes, blend fitting (core/precompiled.hpp).
#define COART_PRECOMPILED_LEARN

#include <coart/learn/blend_keys.hpp>
#include <coart/learn/context_keys.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/fit_blends.hpp>
#include <coart/learn/fit_dominance.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/data_key_shapes.hpp>
