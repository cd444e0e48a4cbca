// Resampling an image from one camera model to another with the same centre (guide 15.1):
// undistortion, linearization, synthetic rotation of the camera, change of focal length.
//
//   auto undistorted = camera_transform(image, distorted_pinhole, ideal_pinhole);
//   auto linear = linearize_camera_transform(image, cahvor, ConstantEdgeExtension(),
//                                            BicubicInterpolation());
//   CameraTransform<CAHVORModel, CAHVModel> ctx(cahvor, cahv);   // to compose by hand
//   ImageView<float> out = transform(image, ctx);
//
// Output pixel p of the destination camera sees the ray (dst.camera_center(p),
// dst.pixel_to_vector(p)); the source camera images that ray's point at one unit along it,
// and the image is interpolated there. For concentric cameras (the same centre) the
// distance along the ray does not matter. A destination pixel without a ray, or whose point the
// source camera cannot image (the models' row maps give NaN: the no-projection rule of
// CameraModel.h), gives a zero pixel whatever the edge extension. No exception is thrown or
// caught per pixel for the built-in models.
//
// The models are copied into the transform (so a lazy result may outlive them), except an
// abstract model type such as CameraModel, which is held by reference and must outlive it.
#ifndef VW_CAMERA_CAMERATRANSFORM_H
#define VW_CAMERA_CAMERATRANSFORM_H

#include <vw/Camera/CameraModel.h>
#include <vw/Image/TransformFunctors.h>
#include <vw/Image/TransformView.h>

#include <type_traits>

namespace vw {
namespace camera {

namespace detail {
/// A copy of a concrete model, or a reference to an abstract one.
template <class M>
using HeldModel = std::conditional_t<std::is_abstract_v<M>, M const&, M>;

/// The pixel of `to` seeing the point one unit along the ray of pixel `pix` of `from`;
/// NaN where either model has no projection (the transform then gives a zero pixel). By the
/// models' row maps, so without exceptions for the built-in models.
inline Vector2 map_pixel(CameraModel const& from, CameraModel const& to, Vector2 const& pix) {
  Vector3 center, dir;
  from.pixel_to_ray_row(&pix, &center, &dir, 1);
  Vector3 const point = center + dir;
  Vector2 out;
  to.point_to_pixel_row(&point, &out, 1);
  return out;
}
} // namespace detail

/// The transform functor between two camera models: reverse() maps a destination pixel to
/// the source pixel seeing the same ray, forward() the other way.
template <class SrcModel, class DstModel>
class CameraTransform : public TransformBase<CameraTransform<SrcModel, DstModel>> {
  static_assert(std::is_base_of_v<CameraModel, SrcModel> && std::is_base_of_v<CameraModel, DstModel>,
                "CameraTransform needs two camera models");
  detail::HeldModel<SrcModel> m_src;
  detail::HeldModel<DstModel> m_dst;

public:
  CameraTransform(SrcModel const& src, DstModel const& dst) : m_src(src), m_dst(dst) {}

  /// Destination pixel -> source pixel.
  Vector2 reverse(Vector2 const& p) const { return detail::map_pixel(m_dst, m_src, p); }
  /// reverse() of the n pixels (x0 + i, y): by the models' own map_pixel_row(from, to, x0, y,
  /// n, sx, sy) when they have one (found by argument-dependent lookup; PinholeModel's runs
  /// without per-pixel calls), else by the destination's pixel_to_ray_row and the source's
  /// point_to_pixel_row (map_pixel_row_by_rays).
  void reverse_row(int32 x0, int32 y, int32 n, double* sx, double* sy) const {
    if constexpr (requires { map_pixel_row(m_dst, m_src, x0, y, n, sx, sy); }) {
      map_pixel_row(m_dst, m_src, x0, y, n, sx, sy);
    } else {
      map_pixel_row_by_rays(m_dst, m_src, x0, y, n, sx, sy);
    }
  }
  /// Source pixel -> destination pixel.
  Vector2 forward(Vector2 const& p) const { return detail::map_pixel(m_src, m_dst, p); }

  SrcModel const& source_model() const { return m_src; }
  DstModel const& destination_model() const { return m_dst; }
};

/// `image` (taken with src_model) as dst_model would have seen it, with the input's size
/// unless cols and rows are given. Defaults as transform(): zero edge, bilinear.
template <ImageViewConcept V, class Src, class Dst, EdgeExtensionMode E, InterpolationMode I>
auto camera_transform(V const& image, Src const& src_model, Dst const& dst_model, E edge, I interp) {
  return transform(image, CameraTransform<Src, Dst>(src_model, dst_model), edge, interp);
}
template <ImageViewConcept V, class Src, class Dst, EdgeExtensionMode E, InterpolationMode I>
auto camera_transform(V const& image, Src const& src_model, Dst const& dst_model, int32 cols,
                      int32 rows, E edge, I interp) {
  return transform(image, CameraTransform<Src, Dst>(src_model, dst_model), cols, rows, edge, interp);
}
template <ImageViewConcept V, class Src, class Dst, EdgeExtensionMode E>
auto camera_transform(V const& image, Src const& src_model, Dst const& dst_model, E edge) {
  return camera_transform(image, src_model, dst_model, edge, BilinearInterpolation());
}
template <ImageViewConcept V, class Src, class Dst>
auto camera_transform(V const& image, Src const& src_model, Dst const& dst_model) {
  return camera_transform(image, src_model, dst_model, ZeroEdgeExtension(), BilinearInterpolation());
}

/// `image` resampled to the distortion-free model that best fits `model` over the image:
/// camera_transform(image, model, linearize_camera(model, cols, rows), edge, interp). Works
/// for every model with a linearize_camera overload: PinholeModel (to the best-fit
/// distortion-free pinhole), CAHVORModel and CAHVOREModel (to a CAHVModel), CAHVModel.
template <ImageViewConcept V, class Model, EdgeExtensionMode E, InterpolationMode I>
auto linearize_camera_transform(V const& image, Model const& model, E edge, I interp) {
  return camera_transform(image, model, linearize_camera(model, image.cols(), image.rows()), edge, interp);
}
template <ImageViewConcept V, class Model, EdgeExtensionMode E>
auto linearize_camera_transform(V const& image, Model const& model, E edge) {
  return linearize_camera_transform(image, model, edge, BilinearInterpolation());
}
template <ImageViewConcept V, class Model>
auto linearize_camera_transform(V const& image, Model const& model) {
  return linearize_camera_transform(image, model, ZeroEdgeExtension(), BilinearInterpolation());
}

} // namespace camera
} // namespace vw

#endif // VW_CAMERA_CAMERATRANSFORM_H
