// Umbrella header of the Core module: exceptions, logging, settings, threads, cache, progress.
#ifndef VW_CORE_H
#define VW_CORE_H

#include <vw/FundamentalTypes.h>
#include <vw/TypeDeduction.h>
#include <vw/Core/Exception.h>

#endif
