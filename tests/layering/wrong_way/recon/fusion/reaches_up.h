#pragma once
// A fixture for the layering check (tools/check_layering.cmake): fusion reaching up into splat/.
#include "recon/fusion/fuse.h"
#include "splat/gaussian.h"
