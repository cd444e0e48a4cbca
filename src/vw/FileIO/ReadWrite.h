// read_image(image, filename) and write_image(filename, view): whole images to and from
// files, the file type chosen by the extension (case-insensitive), pixels converted with
// rescaling between the file's format and the view's pixel type.
#ifndef VW_FILEIO_READWRITE_H
#define VW_FILEIO_READWRITE_H

#include <vw/FileIO/DiskImageResource.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>

#include <string>

namespace vw {

/// Reads the whole of resource into image (resized to it), converting to PixelT.
template <class PixelT> void read_image(ImageView<PixelT>& image, DiskImageResource const& resource) {
  image.set_size(resource.cols(), resource.rows(), resource.planes());
  resource.read(image_buffer_of(image), BBox2i(0, 0, resource.cols(), resource.rows()));
}

/// Reads the image file into image, e.g. an RGB file into PixelGrayA<float>: gray values in
/// 0..1 with opaque alpha. IOErr when the file cannot be read.
template <class PixelT> void read_image(ImageView<PixelT>& image, std::string const& filename) {
  auto resource = DiskImageResource::open(filename);
  read_image(image, *resource);
}

/// Writes the view (rasterized first) into the resource, which must be its size.
template <class ViewT> void write_image(DiskImageResource& resource, ImageViewBase<ViewT> const& view) {
  using P = typename ViewT::pixel_type;
  ImageView<P> image = view.impl();
  resource.write(image_buffer_of(image), BBox2i(0, 0, image.cols(), image.rows()));
  resource.flush();
}

/// Writes the view to the file, in the format the driver has closest to the view's pixel
/// type (alpha composited onto black when the format has none).
template <class ViewT> void write_image(std::string const& filename, ImageViewBase<ViewT> const& view) {
  using P = typename ViewT::pixel_type;
  ViewT const& v = view.impl();
  ImageFormat f;
  f.cols = v.cols();
  f.rows = v.rows();
  f.planes = v.planes();
  f.pixel_format = PixelFormatID_v<P>;
  f.channel_type = ChannelTypeID_v<PixelChannelType_t<P>>;
  auto resource = DiskImageResource::create(filename, f);
  write_image(*resource, view);
}

} // namespace vw

#endif // VW_FILEIO_READWRITE_H
