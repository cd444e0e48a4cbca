// StereoView (guide §12.4): a disparity map seen as the lazy image of the 3-D points it
// triangulates to, computed tile by tile when rasterized or written.
//
//   StereoView<DiskImageView<PixelMask<Vector2f>>> cloud(disparity, &left_camera, &right_camera);
//   write_image("run-PC.tif", cloud);          // 3 float64 samples per pixel, streamed
//   double miss = cloud.error(120, 80);       // the rays' distance at one pixel
//   ImageView<Vector3> points = stereo_triangulate(disparity, model);
//
// Pixel (x, y) is StereoModel's point for (x, y) and (x, y) + d, (0, 0, 0) where d is invalid
// (and for parallel rays). The cameras are borrowed and must outlive the view.
#ifndef VW_STEREO_STEREOVIEW_H
#define VW_STEREO_STEREOVIEW_H

#include <vw/Core/ScratchArena.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>
#include <vw/Stereo/DisparityMap.h>
#include <vw/Stereo/StereoModel.h>

#include <cmath>
#include <limits>
#include <utility>

namespace vw {
namespace stereo {

template <class DispT> class StereoView : public ImageViewBase<StereoView<DispT>> {
  static_assert(DisparityView<DispT>, "StereoView needs a view of PixelMask<Vector2> disparities");

public:
  using pixel_type = Vector3;
  using result_type = Vector3;
  using prerasterize_type = BufferView<Vector3>;

  StereoView(DispT disparity, camera::CameraModel const* camera1, camera::CameraModel const* camera2)
      : StereoView(std::move(disparity), StereoModel(camera1, camera2)) {}
  StereoView(DispT disparity, StereoModel const& model) : m_d(std::move(disparity)), m_model(model) {}

  int32 cols() const { return m_d.cols(); }
  int32 rows() const { return m_d.rows(); }
  int32 planes() const { return 1; }

  Vector3 operator()(int32 x, int32 y, int32 = 0) const {
    double err;
    return triangulate(x, y, err);
  }
  /// The distance between the two rays at (x, y) (0 where the disparity is invalid).
  double error(int32 x, int32 y) const {
    double err;
    triangulate(x, y, err);
    return err;
  }

  /// Triangulates bbox a row at a time through the cameras' row maps.
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<Vector3> out = vw::detail::scratch_image<Vector3>(bbox.width(), bbox.height(), 1);
    if (!bbox.empty()) {
      auto const src = m_d.prerasterize(bbox);
      ScratchArray<Vector2> p1(std::size_t(bbox.width())), p2(std::size_t(bbox.width()));
      for (int32 j = 0; j < bbox.height(); ++j) {
        int32 const y = bbox.min().y() + j;
        auto const r = src.row(y, 0);
        for (int32 i = 0; i < bbox.width(); ++i) {
          int32 const x = bbox.min().x() + i;
          pixels(r[x], x, y, p1[i], p2[i]);
        }
        m_model.triangulate_row(p1.data(), p2.data(), &out(0, j), nullptr, std::size_t(bbox.width()));
      }
    }
    return prerasterize_type(std::move(out), bbox.min().x(), bbox.min().y(), cols(), rows());
  }

  /// Reads the disparity of each pixel only, but into a buffer of another pixel type.
  MemoryReads reads_memory(MemoryLayout const& dest) const { return reads_elsewhere(view_reads_memory(m_d, dest)); }

  DispT const& disparity() const { return m_d; }
  StereoModel const& model() const { return m_model; }

private:
  template <class P> static void pixels(P const& d, int32 x, int32 y, Vector2& p1, Vector2& p2) {
    double const nan = std::numeric_limits<double>::quiet_NaN();
    p1 = Vector2(double(x), double(y));
    p2 = is_valid(d) ? Vector2(x + double(d.child()[0]), y + double(d.child()[1])) : Vector2(nan, nan);
  }
  Vector3 triangulate(int32 x, int32 y, double& err) const {
    Vector2 p1, p2;
    pixels(m_d(x, y), x, y, p1, p2);
    Vector3 point;
    m_model.triangulate_row(&p1, &p2, &point, &err, 1);
    return point;
  }

  DispT m_d;
  StereoModel m_model;
};

/// The lazy point cloud of a disparity map (StereoView).
template <DisparityView DispT> StereoView<DispT> stereo_triangulate(DispT const& disparity, StereoModel const& model) {
  return StereoView<DispT>(disparity, model);
}
template <DisparityView DispT>
StereoView<DispT> stereo_triangulate(DispT const& disparity, camera::CameraModel const* camera1,
                                     camera::CameraModel const* camera2) {
  return StereoView<DispT>(disparity, camera1, camera2);
}

}  // namespace stereo
}  // namespace vw

#endif  // VW_STEREO_STEREOVIEW_H
