#define VW_PROBE_NAME run_portable
#include "KernelProbe.inc"
