#include "api.h"

int countFrames(const Options& options) { return options.frames; }

#ifdef ABI_GREW
int countFramesTwice(const Options& options) { return 2 * options.frames; }
#endif
