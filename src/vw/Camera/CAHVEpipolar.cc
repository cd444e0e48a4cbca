// Epipolar rectification of a CAHV pair: see CAHVEpipolar.h for the construction.
#include <vw/Camera/CAHVEpipolar.h>

#include <vw/Core/Exception.h>

#include <utility>

namespace vw::camera {

void epipolar(CAHVModel const& src0, CAHVModel const& src1, CAHVModel& dst0, CAHVModel& dst1) {
  Vector3 const baseline = src1.C - src0.C;
  double const nb = norm_2(baseline);
  if (!(nb > 0))
    vw_throw(ArgumentErr() << "epipolar: the two cameras have the same centre " << src0.C);
  Vector3 h = baseline / nb;
  if (dot_prod(h, src0.hprime() + src1.hprime()) < 0) h = -h;

  Vector3 const a0 = normalize(src0.A), a1 = normalize(src1.A), mean = a0 + a1;
  Vector3 a = mean - h * dot_prod(mean, h);
  if (!(norm_2(a) > 1e-6 * norm_2(mean)))
    vw_throw(ArgumentErr() << "epipolar: the baseline " << baseline
                           << " is along the viewing direction; such a pair has no "
                              "row-aligned rectification");
  a = normalize(a);
  Vector3 v = cross_prod(a, h);
  if (dot_prod(v, src0.vprime() + src1.vprime()) < 0) v = -v;

  double const hs = (src0.hs() + src1.hs()) / 2, vs = (src0.vs() + src1.vs()) / 2;
  // Where the rectified model (before its principal point is set) images each source's
  // axis; the principal point moves the mean of those to the mean source principal point.
  double hc = 0, vc = 0;
  for (auto const& [src, axis] : {std::pair{&src0, a0}, std::pair{&src1, a1}}) {
    double const depth = dot_prod(axis, a);
    if (!(depth > 0))
      vw_throw(ArgumentErr() << "epipolar: the axis " << src->A
                             << " of a source is 90 degrees or more from the common axis " << a);
    hc += (src->hc() - hs * dot_prod(axis, h) / depth) / 2;
    vc += (src->vc() - vs * dot_prod(axis, v) / depth) / 2;
  }
  Vector3 const H = h * hs + a * hc, V = v * vs + a * vc;
  dst0 = CAHVModel(src0.C, a, H, V);
  dst1 = CAHVModel(src1.C, a, H, V);
}

} // namespace vw::camera
