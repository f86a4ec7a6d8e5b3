// tiny_gltf.h as this library compiles it: without images (the hand mesh needs geometry and
// skin only, and this keeps stb out of the build). Every includer must see the same macros, so
// they are set here, once; tinygltf_impl.cc emits the implementation.
#pragma once

#ifndef TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE
#endif
#ifndef TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#endif
#ifndef TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#endif
#include <tiny_gltf.h>
