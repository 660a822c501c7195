// coart::precompiled: the instantiations of EM-PCA and the covariance PCA (core/precompiled.hpp).
#define COART_PRECOMPILED_PCA

#include <coart/prep/em_pca.hpp>
