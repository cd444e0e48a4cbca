// DiskImageView<PixelT>: a lazy, read-only view of an image file. Nothing is read when it is
// made; pixels are read block by block (the file's native block size) when the view is
// rasterized, converted to PixelT, and kept in the system cache (vw_system_cache(), sized by
// vw_settings().set_system_cache_size()), so images far larger than memory can be processed:
//
//   DiskImageView<PixelRGB<float>> image("huge.tif");
//   write_image("out.tif", 0.5f * image + 0.25f, options);   // streams, in bounded memory
//
// Blocks evicted from the cache are read again when needed. Copies share the file and the
// cached blocks. Reading from several threads at once is safe.
//
// A view made from a filename holds its file through the open-file cache
// (vw/FileIO/OpenFileCache.h): at most vw_settings().max_open_files() such files are open at
// once, so thousands of views (a mosaic's inputs) can coexist; a file closed to make room is
// reopened by name when one of its blocks is next read.
#ifndef VW_FILEIO_DISKIMAGEVIEW_H
#define VW_FILEIO_DISKIMAGEVIEW_H

#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/ImageBuffer.h>
#include <vw/FileIO/OpenFileCache.h>
#include <vw/Image/BlockRasterize.h>
#include <vw/Image/BufferView.h>
#include <vw/Image/ImageView.h>
#include <vw/Image/ImageViewBase.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>

namespace vw {
namespace detail {

/// The uncached view of a resource: every rasterize reads the file. DiskImageView puts a
/// block cache in front of it.
template <class PixelT> class DiskResourceView : public ImageViewBase<DiskResourceView<PixelT>> {
public:
  using pixel_type = PixelT;
  using result_type = PixelT;
  using prerasterize_type = BufferView<PixelT>;

  DiskResourceView(CachedResource resource, std::optional<bool> rescale = std::nullopt)
      : m_resource(std::move(resource)), m_rescale(rescale) {}

  int32 cols() const { return m_resource.cols(); }
  int32 rows() const { return m_resource.rows(); }
  /// One for generic pixels (Vector<T,N>), whose channels are the file's bands.
  int32 planes() const {
    return is_generic_pixel_format(unmasked_pixel_format(PixelFormatID_v<PixelT>)) ? 1 : m_resource.planes();
  }

  PixelT operator()(int32 x, int32 y, int32 p = 0) const {
    ImageView<PixelT> one(1, 1, planes());
    read_into(one, BBox2i(x, y, 1, 1));
    return one(0, 0, p);
  }
  prerasterize_type prerasterize(BBox2i const& bbox) const {
    ImageView<PixelT> buffer = scratch_image<PixelT>(bbox.width(), bbox.height(), planes());
    read_into(buffer, bbox);
    return prerasterize_type(buffer, bbox.min().x(), bbox.min().y(), cols(), rows());
  }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    if constexpr (HasStrides_v<DestT>) {  // read_into addresses its strides
      check_rasterize_sizes(planes(), bbox, dest.cols(), dest.rows(), dest.planes());
      read_into(dest, bbox);
    } else {
      rasterize_rows(prerasterize(bbox), dest, bbox, 0, 0);
    }
  }
  /// It reads the file, never memory (Aliasing.h).
  MemoryReads reads_memory(MemoryLayout const&) const { return MemoryReads::none; }

private:
  template <class MemT> void read_into(MemT const& dest, BBox2i const& bbox) const {
    ImageBuffer buf = image_buffer_of(dest);
    buf.rescale = m_rescale;
    auto const resource = m_resource.get();  // reopens the file if it was closed
    read_resource(buf, *resource, bbox);
  }
  CachedResource m_resource;
  std::optional<bool> m_rescale;
};

} // namespace detail

template <class PixelT> class DiskImageView : public ImageViewBase<DiskImageView<PixelT>> {
  using Blocks = BlockRasterizeView<detail::DiskResourceView<PixelT>>;

public:
  using pixel_type = PixelT;
  using result_type = PixelT;
  using prerasterize_type = typename Blocks::prerasterize_type;

  /// Opens the file (IOErr if it cannot be opened) and leaves it in the open-file cache;
  /// reads no pixels yet. `cache` is the block cache.
  explicit DiskImageView(std::string const& filename, Cache& cache = vw_system_cache())
      : DiskImageView(CachedResource(filename), cache) {}
  /// With read options (options.rescale = false: an int16 DEM read as float keeps its
  /// values).
  DiskImageView(std::string const& filename, ImageReadOptions const& options, Cache& cache = vw_system_cache())
      : DiskImageView(CachedResource(filename), options, cache) {}
  /// A view of an open resource, which it shares and keeps open (no open-file cache).
  explicit DiskImageView(std::shared_ptr<DiskImageResource const> resource, Cache& cache = vw_system_cache())
      : DiskImageView(CachedResource(std::move(resource)), cache) {}
  DiskImageView(std::shared_ptr<DiskImageResource const> resource, ImageReadOptions const& options,
                Cache& cache = vw_system_cache())
      : DiskImageView(CachedResource(std::move(resource)), options, cache) {}
  /// A view of a resource held as `resource` says (see OpenFileCache.h).
  explicit DiskImageView(CachedResource resource, Cache& cache = vw_system_cache())
      : DiskImageView(std::move(resource), ImageReadOptions{}, cache) {}
  DiskImageView(CachedResource resource, ImageReadOptions const& options, Cache& cache = vw_system_cache())
      : m_blocks(detail::DiskResourceView<PixelT>(resource, options.rescale), block_size_of(resource), cache),
        m_resource(std::move(resource)) {}

  int32 cols() const { return m_blocks.cols(); }
  int32 rows() const { return m_blocks.rows(); }
  int32 planes() const { return m_blocks.planes(); }
  PixelT operator()(int32 x, int32 y, int32 p = 0) const { return m_blocks(x, y, p); }
  auto row(int32 y, int32 p = 0) const { return m_blocks.row(y, p); }
  prerasterize_type prerasterize(BBox2i const& bbox) const { return m_blocks.prerasterize(bbox); }
  MemoryReads reads_memory(MemoryLayout const& dest) const { return m_blocks.reads_memory(dest); }
  template <class DestT> void rasterize(DestT const& dest, BBox2i const& bbox) const {
    m_blocks.rasterize(dest, bbox);
  }

  /// The resource, opened again first if the open-file cache had closed it; keep the
  /// pointer only while you use it, or the file stays open.
  std::shared_ptr<DiskImageResource const> resource() const { return m_resource.get(); }
  /// How the view holds its file (its open state and open count, for instance).
  CachedResource const& cached_resource() const { return m_resource; }
  std::string const& filename() const { return m_resource.filename(); }
  /// The block size pixels are read and cached in.
  Vector2i block_size() const { return m_blocks.block_size(); }
  /// Drops this view's blocks from the cache (e.g. after the file changed on disk).
  void invalidate() const { m_blocks.invalidate(); }

private:
  static Vector2i block_size_of(CachedResource const& r) {
    Vector2i b = r.native_block_size();
    if (b.x() <= 0 || b.y() <= 0) b = Vector2i(r.cols(), r.rows());
    return Vector2i(std::max(b.x(), 1), std::max(b.y(), 1));
  }
  Blocks m_blocks;
  CachedResource m_resource;
};

template <class P> struct PrefersDirectRasterize<DiskImageView<P>> : std::true_type {};

} // namespace vw

#endif // VW_FILEIO_DISKIMAGEVIEW_H
