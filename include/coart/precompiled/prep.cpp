// coart::precompiled: the instantiations of preprocessing but PCA (pca.cpp): gap filling, channel
// selection, normalization, resampling, rigid alignment (core/precompiled.hpp).
#define COART_PRECOMPILED_PREP

#include <coart/prep/fill_gaps.hpp>
#include <coart/prep/motion_track.hpp>
#include <coart/prep/normalize.hpp>
#include <coart/prep/resample.hpp>
#include <coart/prep/rigid_normalize.hpp>
