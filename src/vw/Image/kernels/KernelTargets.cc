// Which instruction set the row kernels run with (RowKernels.h). Compiled for the same
// targets as the kernels (HwyTargets.h), so its dispatch is theirs.
#include <vw/Image/kernels/HwyTargets.h>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vw/Image/kernels/KernelTargets.cc"
#include <hwy/foreach_target.h>  // must come before highway.h

#include <hwy/highway.h>
#include <vw/Core/Exception.h>
#include <vw/Image/RowKernels.h>

HWY_BEFORE_NAMESPACE();
namespace vw::detail::HWY_NAMESPACE {
char const* KernelTargetName() { return hwy::TargetName(HWY_TARGET); }
} // namespace vw::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vw::detail {

HWY_EXPORT(KernelTargetName);

std::string row_kernel_target() { return HWY_DYNAMIC_DISPATCH(KernelTargetName)(); }

namespace {
int64_t g_forced = 0;  // the target set_row_kernel_target chose (0: none)

/// The compiled targets this CPU runs, best (lowest bit) first.
std::vector<int64_t> runnable_targets() {
  hwy::SetSupportedTargetsForTest(0);  // the CPU's own set, not the one chosen
  int64_t const cpu = hwy::SupportedTargets();
  hwy::SetSupportedTargetsForTest(g_forced);
  std::vector<int64_t> out;
  for (int64_t bits = HWY_TARGETS & cpu; bits != 0; bits &= bits - 1) out.push_back(bits & -bits);
  return out;
}
} // namespace

std::vector<std::string> row_kernel_targets() {
  std::vector<std::string> names;
  for (int64_t t : runnable_targets()) names.emplace_back(hwy::TargetName(t));
  return names;
}

void set_row_kernel_target(std::string const& name) {
  int64_t chosen = 0;
  if (!name.empty()) {
    for (int64_t t : runnable_targets())
      if (name == hwy::TargetName(t)) chosen = t;
    if (chosen == 0)
      vw_throw(ArgumentErr() << "set_row_kernel_target: \"" << name
                             << "\" is not one of the row kernels' instruction sets on this CPU");
  }
  g_forced = chosen;
  hwy::SetSupportedTargetsForTest(chosen);
}

} // namespace vw::detail
#endif // HWY_ONCE
