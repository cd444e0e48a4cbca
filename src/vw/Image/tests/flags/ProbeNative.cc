#define VW_PROBE_NAME run_native
#include "KernelProbe.inc"
