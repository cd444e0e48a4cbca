// The driver registry behind DiskImageResource::open and ::create.
#include <vw/FileIO/DiskImageResource.h>
#include <vw/FileIO/DiskImageResourceGDAL.h>
#include <vw/FileIO/DiskImageResourceJPEG.h>
#include <vw/FileIO/DiskImageResourceOpenEXR.h>
#include <vw/FileIO/DiskImageResourcePNG.h>
#include <vw/FileIO/DiskImageResourceTIFF.h>
#include <vw/FileIO/DiskImageResourcePDS.h>
#include <vw/Core/Exception.h>

#include <atomic>
#include <cctype>
#include <vector>
#include <filesystem>
#include <map>
#include <mutex>

namespace vw {
namespace {

struct Driver {
  DiskImageResource::OpenFn open_fn;
  DiskImageResource::CreateFn create_fn;
};

std::string normalize_extension(std::string ext) {
  if (!ext.empty() && ext[0] != '.') ext.insert(ext.begin(), '.');
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, Driver> drivers;
};

// ".img" is PDS's extension and also ERDAS Imagine's and others' that GDAL reads: a file
// with no PDS label goes to GDAL when GDAL recognizes it, else to PDS (whose error says
// that the label is missing).
std::unique_ptr<DiskImageResource> open_img(std::string const& filename) {
  if (!DiskImageResourcePDS::has_label(filename) && DiskImageResourceGDAL::supports(filename)) {
    try {
      return DiskImageResourceGDAL::construct_open(filename);
    } catch (IOErr const& e) {
      vw_throw(IOErr() << "\"" << filename << "\": no PDS label, and GDAL cannot read it either: " << e.what());
    }
  }
  return DiskImageResourcePDS::construct_open(filename);
}

void register_builtin(Registry& r) {
  // GDAL first: it never lists a native driver's extension, and a native line below wins anyway.
  for (std::string const& ext : DiskImageResourceGDAL::extensions())
    r.drivers["." + ext] = Driver{&DiskImageResourceGDAL::construct_open, &DiskImageResourceGDAL::construct_create};
  r.drivers[".png"] = Driver{&DiskImageResourcePNG::construct_open, &DiskImageResourcePNG::construct_create};
  r.drivers[".jpg"] = r.drivers[".jpeg"] = Driver{&DiskImageResourceJPEG::construct_open, &DiskImageResourceJPEG::construct_create};
  r.drivers[".exr"] = Driver{&DiskImageResourceOpenEXR::construct_open, &DiskImageResourceOpenEXR::construct_create};
  r.drivers[".tif"] = r.drivers[".tiff"] = Driver{&DiskImageResourceTIFF::construct_open, &DiskImageResourceTIFF::construct_create};
  r.drivers[".img"] = Driver{&open_img, &DiskImageResourcePDS::construct_create};
  r.drivers[".lbl"] = Driver{&DiskImageResourcePDS::construct_open, &DiskImageResourcePDS::construct_create};
}

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    register_builtin(*reg);
    return reg;
  }();
  return *r;
}

Driver find_driver(std::string const& filename) {
  std::string const ext = normalize_extension(std::filesystem::path(filename).extension().string());
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  auto it = ext.size() > 1 ? r.drivers.find(ext) : r.drivers.end();
  if (it == r.drivers.end())
    vw_throw(IOErr() << "\"" << filename << "\": unsupported file type \""
                     << (ext.size() > 1 ? ext : std::string("(no extension)")) << "\"");
  return it->second;
}

std::atomic<bool> g_default_rescale{true};

// Whether dst (one plane) and the resource (several, scalar) differ only in where the
// channels are, so the pixels go through a temporary of the resource's format.
bool needs_temporary(ImageFormat const& mem, ImageFormat const& file) {
  return mem.planes != file.planes && mem.planes == 1 && file.pixel_format == VW_PIXEL_SCALAR;
}

// A bbox-sized buffer in the resource's own format (its planes as planes), for the pixels on
// their way between a one-plane buffer of N-channel pixels and an N-plane resource. Its
// values are the file's as they are: the one convert() next to it does the rescaling.
struct FileFormatTemporary {
  std::vector<unsigned char> pixels;
  ImageBuffer buffer;
  FileFormatTemporary(DiskImageResource const& resource, BBox2i const& bbox) {
    ImageFormat f = resource.format();
    f.cols = bbox.width();
    f.rows = bbox.height();
    pixels.resize(std::size_t(f.cols) * std::size_t(f.rows) * std::size_t(f.planes) * channel_size(f.channel_type) *
                  std::size_t(num_channels(f.pixel_format)));
    buffer = ImageBuffer::contiguous(pixels.data(), f);
    buffer.rescale = false;
  }
};

} // namespace

DiskImageResource::DiskImageResource(std::string filename)
    : m_filename(std::move(filename)), m_rescale(g_default_rescale.load()) {}

DiskImageResource::~DiskImageResource() = default;

double DiskImageResource::nodata_read() const {
  if (!m_nodata_read) vw_throw(ArgumentErr() << "\"" << m_filename << "\" has no nodata value");
  return *m_nodata_read;
}

double DiskImageResource::nodata_write() const {
  if (!m_nodata_write) vw_throw(ArgumentErr() << "\"" << m_filename << "\": no nodata value set for writing");
  return *m_nodata_write;
}

void DiskImageResource::set_default_rescale(bool rescale) { g_default_rescale = rescale; }
bool DiskImageResource::default_rescale() { return g_default_rescale.load(); }

DiskImageResourcePtr DiskImageResource::open(std::string const& filename) {
  return find_driver(filename).open_fn(filename);
}

DiskImageResourcePtr DiskImageResource::open(MemorySource const& source) {
  std::string const ext = normalize_extension(std::filesystem::path(source.name()).extension().string());
  if (ext == ".png") return DiskImageResourcePNG::construct_open_memory(source);
  if (ext == ".jpg" || ext == ".jpeg") return DiskImageResourceJPEG::construct_open_memory(source);
  if (ext == ".tif" || ext == ".tiff") return DiskImageResourceTIFF::construct_open_memory(source);
  if (ext == ".exr") return DiskImageResourceOpenEXR::construct_open_memory(source);
  // PDS only: GDAL's formats behind ".img" are not read from memory (docs/fileio.md).
  if (ext == ".img" || ext == ".lbl") return DiskImageResourcePDS::construct_open_memory(source);
  vw_throw(IOErr() << "\"" << source.name() << "\": file type \"" << (ext.size() > 1 ? ext : std::string("(no extension)"))
                   << "\" cannot be read from memory");
}

DiskImageResourcePtr DiskImageResource::create(std::string const& filename, ImageFormat const& format,
                                               ImageWriteOptions const& options) {
  return find_driver(filename).create_fn(filename, format, options);
}

void read_resource(ImageBuffer const& dst, DiskImageResource const& resource, BBox2i const& bbox) {
  if (!needs_temporary(dst.format, resource.format())) return resource.read(dst, bbox);
  FileFormatTemporary tmp(resource, bbox);
  resource.read(tmp.buffer, bbox);
  ConvertOptions o{dst.rescale.value_or(resource.rescale()), {}, {}};
  if (resource.has_nodata_read()) o.src_nodata = resource.nodata_read();
  try {
    convert(dst, tmp.buffer, o);
  } catch (ArgumentErr const& e) {
    vw_throw(ArgumentErr() << "\"" << resource.filename() << "\" (" << resource.planes() << " planes) cannot be read into "
                           << pixel_format_name(dst.format.pixel_format) << " pixels: " << e.what());
  }
}

void write_resource(DiskImageResource& resource, ImageBuffer const& src, BBox2i const& bbox) {
  if (!needs_temporary(src.format, resource.format())) return resource.write(src, bbox);
  FileFormatTemporary tmp(resource, bbox);
  ConvertOptions o{src.rescale.value_or(resource.rescale()), {}, {}};
  if (resource.has_nodata_write()) o.dst_nodata = resource.nodata_write();
  convert(tmp.buffer, src, o);
  resource.write(tmp.buffer, bbox);
}

void DiskImageResource::register_file_type(std::string const& extension, OpenFn open_fn,
                                           CreateFn create_fn) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  r.drivers[normalize_extension(extension)] = Driver{open_fn, create_fn};
}

bool DiskImageResource::has_file_type(std::string const& extension) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  return r.drivers.count(normalize_extension(extension)) != 0;
}

} // namespace vw
