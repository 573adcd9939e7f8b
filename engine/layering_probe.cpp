// Not part of the library: a slam-layer source that reaches up to the pipeline layer. The ctest
// entry layering_rejects_upward_include builds it and passes only when the build fails, which
// it must, since semap_slam's include roots hold no pipeline/ folder.
#include "pipeline/pipeline.hpp"
