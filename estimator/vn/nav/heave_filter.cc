// PLACEHOLDER until the heave implementation lands: never valid.
#include "vn/nav/heave_filter.h"

namespace vn::nav {
Result<HeaveOptions> heaveOptionsFromYaml(const YAML::Node&) { return HeaveOptions{}; }
Status validate(const HeaveOptions&) { return Status::Ok(); }
HeaveFilter::HeaveFilter(const HeaveOptions& options) : options_(options) {}
void HeaveFilter::update(double time, double, double) { output_.time = time; }
void HeaveFilter::reset() { output_ = HeaveOutput{}; }
}  // namespace vn::nav
