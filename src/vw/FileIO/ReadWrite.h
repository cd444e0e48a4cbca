// read_image(image, filename) and write_image(filename, view): whole images to and from
// files, the file type chosen by the extension (case-insensitive), pixels converted with
// rescaling between the file's format and the view's pixel type. write_image streams any
// view, lazy ones included, block by block into formats stored in tiles or strips, and band
// by band, in order, into PNG and JPEG (ordered_sink).
#ifndef VW_FILEIO_READWRITE_H
#define VW_FILEIO_READWRITE_H

#include <vw/Core/Exception.h>
#include <vw/Core/Progress.h>
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/OrderedSink.h>
#include <vw/FileIO/WriteOptions.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>
#include <vw/Image/Rasterize.h>

#include <algorithm>
#include <mutex>
#include <vector>
#include <string>

namespace vw {

/// Reads all of src into dst (its size), converting, in parallel by the native blocks of src.
void read_resource(ImageBuffer const& dst, DiskImageResource const& src, RasterizeOptions const& options = {});

/// The planes an image of PixelT has for resource: one for generic pixels (Vector<T,N>,
/// masked or not), whose channels are the file's bands; the file's planes otherwise.
template <class PixelT> int32 image_planes_for(DiskImageResource const& resource) {
  return is_generic_pixel_format(unmasked_pixel_format(PixelFormatID_v<PixelT>)) ? 1 : resource.planes();
}

/// Reads the whole of resource into image (resized to it), converting to PixelT; blocks of
/// files stored in tiles or strips are decoded in parallel. A PixelMask image is valid where
/// the file's alpha is non-zero and the value is not the resource's nodata value.
template <class PixelT>
void read_image(ImageView<PixelT>& image, DiskImageResource const& resource, ImageReadOptions const& read_options,
                RasterizeOptions const& options = {}) {
  image.set_size(resource.cols(), resource.rows(), image_planes_for<PixelT>(resource));
  ImageBuffer buf = image_buffer_of(image);
  buf.rescale = read_options.rescale;
  read_resource(buf, resource, options);
}
template <class PixelT>
void read_image(ImageView<PixelT>& image, DiskImageResource const& resource, RasterizeOptions const& options = {}) {
  read_image(image, resource, ImageReadOptions{}, options);
}

/// Reads the image file into image, e.g. an RGB file into PixelGrayA<float>: gray values in
/// 0..1 with opaque alpha; with read_options.rescale = false an int16 DEM into float keeps
/// its metres. IOErr when the file cannot be read.
template <class PixelT>
void read_image(ImageView<PixelT>& image, std::string const& filename, ImageReadOptions const& read_options = {}) {
  auto resource = DiskImageResource::open(filename);
  read_image(image, *resource, read_options);
}

namespace detail {
/// The view into a resource that takes whole-width bands of band_rows rows in order: bands
/// are computed in parallel into a few reused buffers and written strictly in order, so
/// memory holds ordered_sink_slots() bands, never the image.
template <class ViewT>
void write_bands_in_order(DiskImageResource& resource, ViewT const& v, int32 band_rows, RasterizeOptions const& options) {
  using P = typename ViewT::pixel_type;
  std::size_t const bands = std::size_t((int64(v.rows()) + band_rows - 1) / band_rows);
  std::size_t const slots = std::min(bands, ordered_sink_slots(options.num_threads));
  std::vector<ImageView<P>> buffers(slots);
  auto band = [&](std::size_t k) {
    int32 const y = int32(k) * band_rows;
    return BBox2i(0, y, v.cols(), std::min(band_rows, v.rows() - y));
  };
  // Slot s's buffer sized for band k (only the short last band reallocates one).
  auto buffer = [&](std::size_t k, std::size_t s) -> ImageView<P>& {
    BBox2i const b = band(k);
    if (buffers[s].cols() != b.width() || buffers[s].rows() != b.height())
      buffers[s].set_size(b.width(), b.height(), v.planes());
    return buffers[s];
  };
  OrderedSinkOptions o;
  o.num_threads = options.num_threads;
  o.progress = options.progress;
  ordered_sink(
      bands, slots, [&](std::size_t k, std::size_t s) { v.rasterize(buffer(k, s), band(k)); },
      [&](std::size_t k, std::size_t s) { write_resource(resource, image_buffer_of(buffer(k, s)), band(k)); }, o);
}
} // namespace detail

/// Writes the view into the resource, which must be its size, then flushes it. The view is
/// computed in parallel (options.num_threads) and handed to the resource in the blocks it
/// takes (block_write_size()), so a resource that writes in tiles or strips never needs the
/// whole image in memory: DiskImageView -> lazy operations -> write_image runs in bounded
/// memory. A resource with sequential_writes() (PNG, JPEG) gets its bands in order through
/// ordered_sink, still computed in parallel. options.progress hears the fraction of blocks
/// written.
template <class ViewT>
void write_image(DiskImageResource& resource, ImageViewBase<ViewT> const& view,
                 RasterizeOptions const& options = {}) {
  using P = typename ViewT::pixel_type;
  ViewT const& v = view.impl();
  bool const planes_ok = v.planes() == resource.planes() ||
                         (v.planes() == 1 && resource.pixel_format() == VW_PIXEL_SCALAR &&
                          is_generic_pixel_format(unmasked_pixel_format(PixelFormatID_v<P>)));
  if (v.cols() != resource.cols() || v.rows() != resource.rows() || !planes_ok)
    vw_throw(ArgumentErr() << "write_image: a " << v.cols() << "x" << v.rows() << "x" << v.planes()
                           << " view does not fit \"" << resource.filename() << "\" ("
                           << resource.cols() << "x" << resource.rows() << "x" << resource.planes() << ")");
  BBox2i const whole(0, 0, v.cols(), v.rows());
  Vector2i const block = resource.block_write_size();
  if (resource.sequential_writes() && !HasStrides_v<ViewT> && block.y() < v.rows()) {
    detail::write_bands_in_order(resource, v, block.y(), options);
  } else if ((block.x() >= v.cols() && block.y() >= v.rows()) || resource.sequential_writes()) {
    if constexpr (HasStrides_v<ViewT>) {  // written from its own memory
      write_resource(resource, image_buffer_of(v), whole);
    } else {
      ImageView<P> image(v.cols(), v.rows(), v.planes());
      vw::rasterize(v, image, options);
      write_resource(resource, image_buffer_of(image), whole);
    }
  } else {
    std::mutex one_writer;
    bool const concurrent = resource.concurrent_writes();
    RasterizeOptions in_blocks = options;
    in_blocks.tile_size = block;  // the tiles are the blocks the resource takes
    rasterize_to_sink(v, [&](ImageView<P> const& pixels, BBox2i const& where) {
      std::unique_lock lock(one_writer, std::defer_lock);
      if (!concurrent) lock.lock();
      write_resource(resource, image_buffer_of(pixels), where);
    }, in_blocks);
  }
  resource.flush();
}

/// Writes the view to the file, in the format the driver has closest to the view's pixel
/// type (alpha composited onto black when the format has none), laid out and compressed as
/// `write_options` say, streaming as above. The file appears only once it is complete.
/// A PixelMask view's validity goes into an alpha channel (gray+alpha, RGBA, or N+1
/// channels), or with write_options.nodata into that value in the invalid pixels; formats
/// with neither (JPEG) drop the mask and keep the values.
template <class ViewT>
void write_image(std::string const& filename, ImageViewBase<ViewT> const& view,
                 ImageWriteOptions const& write_options, RasterizeOptions const& options = {}) {
  using P = typename ViewT::pixel_type;
  ViewT const& v = view.impl();
  ImageFormat f;
  f.cols = v.cols();
  f.rows = v.rows();
  f.planes = v.planes();
  f.pixel_format = file_pixel_format(PixelFormatID_v<P>, write_options.nodata.has_value());
  f.channel_type = ChannelTypeID_v<PixelChannelType_t<P>>;
  auto resource = DiskImageResource::create(filename, f, write_options);
  if (write_options.rescale) resource->set_rescale(*write_options.rescale);
  if (write_options.nodata) resource->set_nodata_write(*write_options.nodata);
  write_image(*resource, view, options);
}

/// write_image with the driver's default layout and compression.
template <class ViewT> void write_image(std::string const& filename, ImageViewBase<ViewT> const& view) {
  write_image(filename, view, ImageWriteOptions{});
}

/// write_image with a progress callback (e.g. a TerminalProgressCallback).
template <class ViewT>
void write_image(std::string const& filename, ImageViewBase<ViewT> const& view,
                 ImageWriteOptions const& write_options, ProgressCallback const& progress) {
  RasterizeOptions options;
  options.progress = &progress;
  write_image(filename, view, write_options, options);
}

/// Copies the pixels of src into dst (same size), converting with rescaling to dst's pixel
/// format and channel type, in the blocks dst takes, read in parallel: a file-to-file
/// conversion in bounded memory without choosing a pixel type at compile time. src's nodata
/// value becomes dst's (unless dst has one), and a TIFF's GeoTIFF tags go into a TIFF dst.
void copy_resource(DiskImageResource& dst, DiskImageResource const& src, RasterizeOptions const& options = {});

} // namespace vw

#endif // VW_FILEIO_READWRITE_H
