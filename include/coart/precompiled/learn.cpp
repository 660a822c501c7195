// coart::precompiled: the instantiations of preprocessing (PCA, normalization) and of learning
// apart from the model types: the dataset, key shapes, blend fitting (core/precompiled.hpp).
#define COART_PRECOMPILED_PREP
#define COART_PRECOMPILED_LEARN

#include <coart/learn/blend_keys.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/fit_blends.hpp>
#include <coart/learn/fit_dominance.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/relations.hpp>
#include <coart/model/data_key_shapes.hpp>
#include <coart/prep/em_pca.hpp>
#include <coart/prep/fill_gaps.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/prep/normalize.hpp>
#include <coart/prep/resample.hpp>
#include <coart/prep/rigid_normalize.hpp>
