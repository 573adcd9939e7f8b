// Not part of any program: a source compiled with the slam layer's include roots that reaches up
// to the pipeline layer. The ctest entry layering_rejects_upward_include builds it and passes
// only when the build fails for want of the header, which it must: semap_slam's include roots
// hold no pipeline/ folder. (With an allowed include, slam/dense_slam.hpp, the entry fails.)
#include "pipeline/pipeline.hpp"
