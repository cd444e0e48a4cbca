// Umbrella header of the Core module: exceptions, logging, settings, threads, thread pool,
// progress callbacks and the cache, plus the fundamental types and type deduction.
#ifndef VW_CORE_H
#define VW_CORE_H

#include <vw/FundamentalTypes.h>
#include <vw/TypeDeduction.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Settings.h>
#include <vw/Core/Thread.h>
#include <vw/Core/ThreadPool.h>
#include <vw/Core/Progress.h>
#include <vw/Core/Cache.h>

#endif // VW_CORE_H
