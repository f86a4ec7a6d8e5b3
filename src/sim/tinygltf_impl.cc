// The one translation unit that compiles tinygltf (a header-only library: the implementation
// is emitted where TINYGLTF_IMPLEMENTATION is defined), configured in tinygltf_config.h.
#define TINYGLTF_IMPLEMENTATION
#include "sim/tinygltf_config.h"
