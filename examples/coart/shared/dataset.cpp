// The PCA dataset of coart learn, sweep and cv, built from the input pairs (its own translation
// unit: EM-PCA compiles QR and the eigen-solver).
#include "tool.hpp"

#include <coart/learn/dataset.hpp>

namespace coart::tool {

DatasetOptions dataset_options(const InputOptions& o) {
  DatasetOptions d;
  d.channels = o.channels;
  d.pca.dims = o.dims;
  d.pca.variance = o.variance;
  d.balance_units = !o.raw_pca;
  d.normalize.centre = parse_centre(o.normalize);
  d.normalize.scale = o.normalize_scale;
  return d;
}

Dataset build_inputs(const InputOptions& o, const std::vector<TakeInput>& takes) {
  progress("PCA");
  Dataset ds = build_dataset(takes, dataset_options(o));
  progress_done();
  return ds;
}

}  // namespace coart::tool
